#include "calibrate/core/execute.hpp"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <map>
#include <mutex>
#include <stdexcept>
#include <set>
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

namespace {

// A bed's cases in campaign order; the finished ones stay in it (marked), so that the cases
// after them get the thresholds they found (CaseSpec::same_bed_thresholds).
struct GroupCase {
  CaseSpec spec;
  bool finished = false;
};
using BedGroup = std::vector<GroupCase>;

// The beds with cases left to run; counts the finished cases into `sum`.
std::vector<BedGroup> beds_to_run(const std::vector<CaseSpec>& cases, const std::set<std::string>& finished,
                                  ExecSummary& sum, std::size_t& remaining) {
  std::vector<BedGroup> out;
  for (auto& g : group_by_bed(cases)) {
    BedGroup group;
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
    if (any_left) out.push_back(std::move(group));
  }
  return out;
}

void add_threshold(std::vector<CaseSpec::BedThreshold>& to, const CaseResult& r) {
  if (r.threshold_found) to.push_back({r.cohesion_G, r.u_star_t_m_s});
}

// The worker threads and what they share: the next bed to take, the cases running now (for
// the progress) and the tallies of the summary.
class Execution {
 public:
  Execution(const Campaign& campaign, const ResultStore& store, CaseRunner& runner, std::vector<BedGroup> groups,
            std::size_t remaining, ExecSummary& sum)
      : campaign_(campaign), store_(store), runner_(runner), groups_(std::move(groups)), remaining_(remaining),
        sum_(sum), t0_(clock::now()) {}

  // Runs every bed on up to `threads` workers; calls on_progress from this thread every
  // interval_s until the last worker ends.
  void run(int threads, double interval_s, const std::function<void(const ExecProgress&)>& on_progress) {
    const int nthreads = std::max(1, std::min<int>(threads, static_cast<int>(groups_.size())));
    std::vector<std::thread> pool;
    active_workers_ = groups_.empty() ? 0 : nthreads;
    for (int w = 0; w < active_workers_; ++w) pool.emplace_back([this, w] { work(w); });
    {
      std::unique_lock<std::mutex> lk(mu_);
      while (active_workers_ > 0) {
        cv_.wait_for(lk, std::chrono::duration<double>(interval_s));
        if (on_progress) {
          const ExecProgress p = snapshot();
          lk.unlock();
          on_progress(p);
          lk.lock();
        }
      }
    }
    for (auto& t : pool) t.join();
  }

 private:
  using clock = std::chrono::steady_clock;

  void work(int wid) {
    for (;;) {
      BedGroup group;
      {
        std::lock_guard<std::mutex> lk(mu_);
        if (next_group_ >= groups_.size()) break;
        group = groups_[next_group_++];
      }
      run_bed(wid, group);
    }
    std::lock_guard<std::mutex> lk(mu_);
    --active_workers_;
    cv_.notify_all();
  }

  // The cases of one bed in order, each given the thresholds found before it on this bed.
  void run_bed(int wid, const BedGroup& group) {
    std::vector<CaseSpec::BedThreshold> bed_thresholds;
    for (const GroupCase& gc : group) {
      if (gc.finished) {
        try {
          add_threshold(bed_thresholds, store_.load(gc.spec.id));
        } catch (const std::exception&) {
          // finished() vouched for the file; if it went since, the search starts unaided.
        }
        continue;
      }
      CaseSpec c = gc.spec;
      c.same_bed_thresholds = bed_thresholds;
      run_case(wid, c, bed_thresholds);
    }
  }

  void run_case(int wid, const CaseSpec& c, std::vector<CaseSpec::BedThreshold>& bed_thresholds) {
    {
      std::lock_guard<std::mutex> lk(mu_);
      running_[wid] = {c.id, {"start", 0.0}};
    }
    std::string error;
    try {
      CaseResult r = runner_.run(c, campaign_, [&](const std::string& stage, double f) {
        std::lock_guard<std::mutex> lk(mu_);
        running_[wid].second = {stage, std::clamp(f, 0.0, 1.0)};
      });
      if (r.id != c.id) throw std::runtime_error("runner returned case \"" + r.id + "\"");
      store_.save(r);
      add_threshold(bed_thresholds, r);
    } catch (const std::exception& e) {
      error = e.what();
    }
    {
      std::lock_guard<std::mutex> lk(mu_);
      running_.erase(wid);
      --remaining_;
      if (error.empty()) {
        ++sum_.done;
        last_finished_ = c.id;
      } else {
        ++sum_.failed;
        sum_.errors.push_back(c.id + ": " + error);
      }
    }
    cv_.notify_all();
  }

  // Called with mu_ held.
  ExecProgress snapshot() const {
    ExecProgress p;
    p.total = sum_.total;
    p.already_done = sum_.already_done;
    p.done = sum_.done;
    p.failed = sum_.failed;
    p.elapsed_s = std::chrono::duration<double>(clock::now() - t0_).count();
    double partial = 0.0;
    for (const auto& [w, st] : running_) {
      partial += st.second.second;
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.0f%%", 100.0 * st.second.second);
      p.running.push_back(st.first + " (" + st.second.first + ", " + buf + ")");
    }
    const double progressed = static_cast<double>(sum_.done + sum_.failed) + partial;
    if (progressed > 0.0 && p.elapsed_s > 0.0) {
      const double per_s = progressed / p.elapsed_s;
      p.cases_per_hour = per_s * 3600.0;
      p.eta_s = std::max(0.0, (static_cast<double>(remaining_) - partial) / per_s);
    }
    p.last_finished = last_finished_;
    return p;
  }

  const Campaign& campaign_;
  const ResultStore& store_;
  CaseRunner& runner_;
  const std::vector<BedGroup> groups_;
  std::size_t remaining_;
  ExecSummary& sum_;
  const clock::time_point t0_;

  std::mutex mu_;
  std::condition_variable cv_;
  std::size_t next_group_ = 0;
  std::map<int, std::pair<std::string, std::pair<std::string, double>>> running_;  // worker -> (id, (stage, f))
  std::string last_finished_;
  int active_workers_ = 0;
};

}  // namespace

ExecSummary execute(const Campaign& campaign, const std::vector<CaseSpec>& cases,
                    const ResultStore& store, CaseRunner& runner, const ExecOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  ExecSummary sum;
  sum.total = cases.size();
  std::size_t remaining = 0;
  std::vector<BedGroup> groups = beds_to_run(cases, store.finished(), sum, remaining);
  Execution(campaign, store, runner, std::move(groups), remaining, sum)
      .run(options.threads, options.progress_interval_s, options.on_progress);
  sum.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

}  // namespace entrain::cal
