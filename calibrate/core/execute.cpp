#include "calibrate/core/execute.hpp"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace entrain::cal {

Partition parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  auto bad = [&]() -> Partition {
    throw std::invalid_argument("--shard \"" + text + "\": must be i/N with integers 0 <= i < N <= 100000 (e.g. 0/4)");
  };
  if (slash == std::string::npos || slash == 0 || slash + 1 >= text.size()) return bad();
  for (std::size_t k = 0; k < text.size(); ++k)
    if (k != slash && !(text[k] >= '0' && text[k] <= '9')) return bad();
  if (slash > 6 || text.size() - slash - 1 > 6) return bad();
  Partition p;
  p.index = std::stoi(text.substr(0, slash));
  p.count = std::stoi(text.substr(slash + 1));
  if (p.count < 1 || p.count > 100000 || p.index < 0 || p.index >= p.count) return bad();
  return p;
}

namespace {

std::vector<std::vector<CaseSpec>> group_by_bed(const std::vector<CaseSpec>& cases) {
  std::vector<std::vector<CaseSpec>> groups;
  std::map<std::string, std::size_t> at;
  for (const CaseSpec& c : cases) {
    auto it = at.find(c.bed_key);
    if (it == at.end()) {
      at[c.bed_key] = groups.size();
      groups.push_back({c});
    } else {
      groups[it->second].push_back(c);
    }
  }
  return groups;
}

}  // namespace

std::vector<CaseSpec> select_cases(const std::vector<CaseSpec>& all, Partition shard, Partition rank) {
  auto deal = [](const std::vector<CaseSpec>& in, Partition p) {
    std::vector<CaseSpec> out;
    const auto groups = group_by_bed(in);
    for (std::size_t g = 0; g < groups.size(); ++g)
      if (static_cast<int>(g % static_cast<std::size_t>(p.count)) == p.index)
        out.insert(out.end(), groups[g].begin(), groups[g].end());
    return out;
  };
  return deal(deal(all, shard), rank);
}

ExecSummary execute(const Campaign& campaign, const std::vector<CaseSpec>& cases,
                    const ResultStore& store, CaseRunner& runner, const ExecOptions& options) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  ExecSummary sum;
  sum.total = cases.size();

  const std::set<std::string> finished = store.finished();
  // A group lists its bed's cases in campaign order; the finished ones stay in it (marked), so
  // that the cases after them get the thresholds they found (CaseSpec::same_bed_thresholds).
  struct GroupCase {
    CaseSpec spec;
    bool finished = false;
  };
  std::vector<std::vector<GroupCase>> case_groups;
  std::size_t remaining = 0;
  for (auto& g : group_by_bed(cases)) {
    std::vector<GroupCase> group;
    bool any_left = false;
    for (const CaseSpec& c : g) {
      const bool done = finished.count(c.id) > 0;
      if (done) {
        ++sum.already_done;
      } else {
        ++remaining;
        any_left = true;
      }
      group.push_back({c, done});
    }
    if (any_left) case_groups.push_back(std::move(group));
  }
  auto add_threshold = [](std::vector<CaseSpec::BedThreshold>& to, const CaseResult& r) {
    if (r.threshold_found) to.push_back({r.cohesion_G, r.u_star_t_m_s});
  };

  std::mutex mu;
  std::condition_variable cv;
  std::size_t next_group = 0;
  std::map<int, std::pair<std::string, std::pair<std::string, double>>> running;  // worker -> (id, (stage, f))
  std::string last_finished;
  int active_workers = 0;

  auto worker = [&](int wid) {
    for (;;) {
      std::vector<GroupCase> group;
      {
        std::lock_guard<std::mutex> lk(mu);
        if (next_group >= case_groups.size()) break;
        group = case_groups[next_group++];
      }
      std::vector<CaseSpec::BedThreshold> bed_thresholds;
      for (const GroupCase& gc : group) {
        if (gc.finished) {
          try {
            add_threshold(bed_thresholds, store.load(gc.spec.id));
          } catch (const std::exception&) {
            // finished() vouched for the file; if it went since, the search starts unaided.
          }
          continue;
        }
        CaseSpec c = gc.spec;
        c.same_bed_thresholds = bed_thresholds;
        {
          std::lock_guard<std::mutex> lk(mu);
          running[wid] = {c.id, {"start", 0.0}};
        }
        std::string error;
        try {
          CaseResult r = runner.run(c, campaign, [&](const std::string& stage, double f) {
            std::lock_guard<std::mutex> lk(mu);
            running[wid].second = {stage, std::clamp(f, 0.0, 1.0)};
          });
          if (r.id != c.id) throw std::runtime_error("runner returned case \"" + r.id + "\"");
          store.save(r);
          add_threshold(bed_thresholds, r);
        } catch (const std::exception& e) {
          error = e.what();
        }
        {
          std::lock_guard<std::mutex> lk(mu);
          running.erase(wid);
          --remaining;
          if (error.empty()) {
            ++sum.done;
            last_finished = c.id;
          } else {
            ++sum.failed;
            sum.errors.push_back(c.id + ": " + error);
          }
        }
        cv.notify_all();
      }
    }
    std::lock_guard<std::mutex> lk(mu);
    --active_workers;
    cv.notify_all();
  };

  const int nthreads = std::max(1, std::min<int>(options.threads, static_cast<int>(case_groups.size())));
  std::vector<std::thread> pool;
  active_workers = case_groups.empty() ? 0 : nthreads;
  for (int w = 0; w < active_workers; ++w) pool.emplace_back(worker, w);

  auto snapshot = [&]() {
    ExecProgress p;
    p.total = sum.total;
    p.already_done = sum.already_done;
    p.done = sum.done;
    p.failed = sum.failed;
    p.elapsed_s = std::chrono::duration<double>(clock::now() - t0).count();
    double partial = 0.0;
    for (const auto& [w, st] : running) {
      partial += st.second.second;
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.0f%%", 100.0 * st.second.second);
      p.running.push_back(st.first + " (" + st.second.first + ", " + buf + ")");
    }
    const double progressed = static_cast<double>(sum.done + sum.failed) + partial;
    if (progressed > 0.0 && p.elapsed_s > 0.0) {
      const double per_s = progressed / p.elapsed_s;
      p.cases_per_hour = per_s * 3600.0;
      p.eta_s = std::max(0.0, (static_cast<double>(remaining) - partial) / per_s);
    }
    p.last_finished = last_finished;
    return p;
  };

  {
    std::unique_lock<std::mutex> lk(mu);
    while (active_workers > 0) {
      cv.wait_for(lk, std::chrono::duration<double>(options.progress_interval_s));
      if (options.on_progress) {
        const ExecProgress p = snapshot();
        lk.unlock();
        options.on_progress(p);
        lk.lock();
      }
    }
  }
  for (auto& t : pool) t.join();
  sum.wall_s = std::chrono::duration<double>(clock::now() - t0).count();
  return sum;
}

}  // namespace entrain::cal
