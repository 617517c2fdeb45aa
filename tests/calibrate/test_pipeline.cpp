// Store, execution, scheme writer and report, driven by the TEST-ONLY synthetic runner.
#include "calibrate/core/execute.hpp"
#include "calibrate/core/report.hpp"
#include "calibrate/core/report_scheme.hpp"
#include "calibrate/core/scheme_writer.hpp"
#include "calibrate/core/store.hpp"
#include "calibrate/fit/launch_fit.hpp"
#include "calibrate/fit/stats.hpp"
#include "entrain/entrain.h"
#include "tests/calibrate/synthetic_runner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>

using namespace entrain::cal;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

Campaign tiny_campaign(int repeats = 3) {
  return parse_campaign(json{{"format", "entrain-campaign"}, {"version", 1}, {"name", "tiny"},
                             {"materials", {"sand"}}, {"diameters_um", {200, 300}}, {"cohesions_G", {0, 5}},
                             {"u_star", {{"relative_to_threshold", {1.3, 1.8, 2.4}}}}, {"repeats", repeats},
                             {"seed", 7}, {"accuracy", "quick"}, {"fit", {{"bootstrap_replicates", 200}}}});
}

// The tiny campaign with 4 beds of sand and of snow.
Campaign tiny_sand_and_snow_campaign() {
  json j = campaign_to_json(tiny_campaign(4));
  j["materials"] = json::array({json{{"name", "sand"}, {"density_kg_m3", 2650.0}}, json{{"name", "snow"}, {"density_kg_m3", 910.0}}});
  return parse_campaign(j);
}

// Runs the campaign's cases that `keep` accepts into the store, with the synthetic runner.
template <class Keep>
void execute_some(const Campaign& c, const ResultStore& s, Keep keep) {
  std::vector<CaseSpec> some;
  for (const CaseSpec& k : enumerate_cases(c))
    if (keep(k)) some.push_back(k);
  entrain::cal::testing::SyntheticTestRunner runner;
  execute(c, some, s, runner, ExecOptions{});
}

// As the report prints a number.
std::string g4(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string fresh_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("entrain-cal-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p.string();
}

// One bed's rate record at u*, with its sigma.
RateRecord rate_record(double u, double n, double sigma, bool steady) {
  RateRecord q;
  q.u_star_m_s = u;
  q.rate_per_m2_s = n;
  q.rate_sigma_per_m2_s = sigma;
  q.steady = steady;
  return q;
}

// A rate that is an exact fourth power of u*.
double fourth_power_rate(double u) { return 1e6 * std::pow(u / 0.3, 4.0); }

// n case results of sand 200 um at 0 G, without rates.
std::vector<CaseResult> sand_200um_results(std::size_t n) {
  std::vector<CaseResult> results(n);
  for (auto& r : results) {
    r.material = "sand";
    r.diameter_m = 200e-6;
  }
  return results;
}

}  // namespace

TEST(Store, SavesAtomicallyAndRefusesAnotherCampaign) {
  const std::string dir = fresh_dir("store");
  const Campaign c = tiny_campaign();
  const ResultStore s = ResultStore::open_or_create(dir, c);
  entrain::cal::testing::SyntheticTestRunner runner;
  const auto cases = enumerate_cases(c);
  CaseResult r = runner.run(cases[0], c, {});
  r.threshold_probes = 5;
  r.threshold_probes_at_rest = 2;
  s.save(r);
  EXPECT_TRUE(fs::exists(s.case_path(r.id)));
  const CaseResult back = s.load(r.id);
  EXPECT_EQ(back.rates.size(), r.rates.size());
  EXPECT_EQ(back.rates[1].takeoffs[3].speed_m_s, r.rates[1].takeoffs[3].speed_m_s);  // exact round trip
  EXPECT_EQ(back.u_star_t_m_s, r.u_star_t_m_s);
  EXPECT_EQ(back.threshold_probes, 5);
  EXPECT_EQ(back.threshold_probes_at_rest, 2);
  // A leftover temporary file (a write killed before its rename) is not a finished case.
  std::ofstream(fs::path(dir) / "cases" / ".tmp-x.json-1-1") << "{\"trunc";
  // A garbage file is reported, not counted.
  std::ofstream(fs::path(dir) / "cases" / "garbage.json") << "{\"trunc";
  std::vector<std::string> problems;
  EXPECT_EQ(s.finished(&problems), (std::set<std::string>{r.id}));
  EXPECT_EQ(problems.size(), 1u);
  // Reopening with the same campaign works; a changed one is refused with both hashes.
  EXPECT_NO_THROW(ResultStore::open_or_create(dir, c));
  Campaign changed = c;
  changed.cohesions_G = {0, 6};
  try {
    ResultStore::open_or_create(dir, changed);
    FAIL() << "changed campaign accepted";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find(campaign_hash(c)), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(campaign_hash(changed)), std::string::npos) << e.what();
  }
  // A non-empty directory that is no store is refused.
  const std::string other = fresh_dir("notastore");
  fs::create_directories(other);
  std::ofstream(fs::path(other) / "x.txt") << "x";
  EXPECT_THROW(ResultStore::open_or_create(other, c), StoreError);
  fs::remove_all(dir);
  fs::remove_all(other);
}

// A store written while every preset had the step states no ramp; it is read as the step it
// was run with, under its own hash, while a production campaign made now ramps and says so.
TEST(Store, AStoreThatStatesNoRampIsTheStepItWasRunWith) {
  const std::string dir = fresh_dir("step-store");
  fs::create_directories(dir);
  const fs::path shipped = ENTRAIN_SOURCE_DIR "/data/studies/threshold-vs-diameter-sand";
  for (const char* f : {"store.json", "campaign.json"}) fs::copy_file(shipped / f, fs::path(dir) / f);
  ASSERT_FALSE(json::parse(std::ifstream(fs::path(dir) / "campaign.json"))["accuracy"]["overrides"].contains("wind_ramp_s"));
  const ResultStore old_store = ResultStore::open_existing(dir);
  EXPECT_EQ(old_store.campaign().accuracy.name, "production");
  EXPECT_EQ(old_store.campaign().accuracy.wind_ramp_s, 0.0);
  // Its campaign file says the step, and so matches the store.
  EXPECT_NO_THROW(ResultStore::open_or_create(dir, load_campaign(ENTRAIN_SOURCE_DIR "/campaigns/studies/threshold-vs-diameter-sand.json")));

  const std::string now = fresh_dir("ramp-store");
  json j = campaign_to_json(tiny_campaign());
  j["accuracy"] = "production";
  ResultStore::open_or_create(now, parse_campaign(j));
  EXPECT_EQ(json::parse(std::ifstream(fs::path(now) / "campaign.json"))["accuracy"]["overrides"]["wind_ramp_s"], 0.02);
  EXPECT_EQ(ResultStore::open_existing(now).campaign().accuracy.wind_ramp_s, 0.02);
  fs::remove_all(dir);
  fs::remove_all(now);
}

// A store of the seed's wind (the shipped seed-faithful Table 2, written while every preset
// blew Eq. 10 steadily) states no wall law and no gusts: it is read as it was run, under its
// own hash, its campaign file (campaigns/jia-wang-table2-seed.json) matches it, and the
// product's Table 2 campaign, on today's near-bed flow, is another campaign, refused.
TEST(Store, ASeedWindStoreIsReadAsRunAndTodaysNearBedCampaignIsAnother) {
  const std::string dir = fresh_dir("seed-wind-store");
  fs::create_directories(dir);
  const fs::path shipped = ENTRAIN_SOURCE_DIR "/data/table2";
  for (const char* f : {"store.json", "campaign.json"}) fs::copy_file(shipped / f, fs::path(dir) / f);
  const json stored = json::parse(std::ifstream(fs::path(dir) / "campaign.json"))["accuracy"]["overrides"];
  ASSERT_FALSE(stored.contains("wall_law"));
  ASSERT_FALSE(stored.contains("gusts"));
  const ResultStore s = ResultStore::open_existing(dir);
  EXPECT_EQ(s.campaign().accuracy.wall_law, "seed");
  EXPECT_FALSE(s.campaign().accuracy.gusts);
  EXPECT_NO_THROW(ResultStore::open_or_create(dir, load_campaign(ENTRAIN_SOURCE_DIR "/campaigns/jia-wang-table2-seed.json")));
  const Campaign product = load_campaign(ENTRAIN_SOURCE_DIR "/campaigns/jia-wang-table2.json");
  EXPECT_EQ(product.accuracy.wall_law, "christoffersen-jonsson");
  EXPECT_TRUE(product.accuracy.gusts);
  EXPECT_THROW(ResultStore::open_or_create(dir, product), StoreError);
  fs::remove_all(dir);
}

// A store of the quick preset before it ramped and stopped its rate runs at 100 take-offs
// (campaigns/studies/quick-old.json spells that preset out) states neither: it is read as it
// was run, under its own hash, and today's quick campaign is another campaign, refused.
TEST(Store, AnOldQuickStoreIsReadAsRunAndRefusesTodaysQuickCampaign) {
  const std::string dir = fresh_dir("old-quick-store");
  const Campaign old_quick = load_campaign(ENTRAIN_SOURCE_DIR "/campaigns/studies/quick-old.json");
  EXPECT_EQ(old_quick.name, parse_campaign(quick_campaign_json()).name);
  ResultStore::open_or_create(dir, old_quick);
  const json stored = json::parse(std::ifstream(fs::path(dir) / "campaign.json"))["accuracy"]["overrides"];
  ASSERT_FALSE(stored.contains("wind_ramp_s"));
  ASSERT_FALSE(stored.contains("rate_target_takeoffs"));
  const ResultStore s = ResultStore::open_existing(dir);  // throws where the hashes disagree
  EXPECT_EQ(s.campaign().accuracy.wind_ramp_s, 0.0);
  EXPECT_EQ(s.campaign().accuracy.rate_target_takeoffs, 0);
  EXPECT_EQ(s.hash(), campaign_hash(old_quick));
  try {
    ResultStore::open_or_create(dir, parse_campaign(quick_campaign_json()));
    ADD_FAILURE() << "today's quick campaign was not refused";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("the campaign changed"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

// Every shipped Table 2 store (data/table2*: the product's, the seed-faithful one, a rerun in
// progress) belongs to the campaign file its store.json names under today's code: a later
// session resumes it instead of starting over, and every case file in it reads.
TEST(Store, EveryShippedTable2StoreIsItsCampaignFilesAndResumable) {
  std::size_t stores = 0;
  for (const auto& e : fs::directory_iterator(ENTRAIN_SOURCE_DIR "/data")) {
    const fs::path shipped = e.path();
    if (shipped.filename().string().rfind("table2", 0) != 0 || !fs::exists(shipped / "store.json")) continue;
    ++stores;
    const std::string dir = fresh_dir("table2-store");
    fs::copy(shipped, dir, fs::copy_options::recursive);
    const std::string file = json::parse(std::ifstream(shipped / "store.json")).at("campaign_file").get<std::string>();
    EXPECT_EQ(file.rfind("campaigns/jia-wang-table2", 0), 0u) << shipped << ": " << file;
    const Campaign c = load_campaign(ENTRAIN_SOURCE_DIR "/" + file);
    EXPECT_EQ(c.accuracy.wind_ramp_s, 0.02) << file;
    const ResultStore s = ResultStore::open_or_create(dir, c);  // throws on another hash
    std::vector<std::string> problems;
    const std::set<std::string> done = s.finished(&problems);
    EXPECT_TRUE(problems.empty()) << problems.front();
    std::size_t files = 0;
    for (const auto& f : fs::directory_iterator(fs::path(dir) / "cases")) files += f.path().extension() == ".json";
    EXPECT_EQ(done.size(), files);
    // finished() has read every file in full (ResultStore::load); each is one of the campaign's.
    std::set<std::string> ids;
    for (const auto& k : enumerate_cases(c)) ids.insert(k.id);
    for (const auto& id : done) EXPECT_TRUE(ids.count(id)) << id;
    fs::remove_all(dir);
  }
  EXPECT_GE(stores, 1u);
}

TEST(Execute, RunsEveryCaseOnceAndResumes) {
  const std::string dir = fresh_dir("exec");
  const Campaign c = tiny_campaign();
  const ResultStore s = ResultStore::open_or_create(dir, c);
  const auto cases = enumerate_cases(c);
  entrain::cal::testing::SyntheticTestRunner runner;
  runner.fail_id = cases[3].id;
  ExecOptions o;
  o.threads = 3;
  o.progress_interval_s = 0.01;
  std::size_t progress_calls = 0, last_total = 0;
  o.on_progress = [&](const ExecProgress& p) {
    ++progress_calls;
    last_total = p.total;
  };
  const ExecSummary a = execute(c, cases, s, runner, o);
  EXPECT_EQ(a.total, cases.size());
  EXPECT_EQ(a.done, cases.size() - 1);
  EXPECT_EQ(a.failed, 1u);
  ASSERT_EQ(a.errors.size(), 1u);
  EXPECT_NE(a.errors[0].find(cases[3].id), std::string::npos);
  EXPECT_GE(progress_calls, 1u);
  EXPECT_EQ(last_total, cases.size());
  EXPECT_EQ(s.finished().size(), cases.size() - 1);
  // Rerun: only the failed case runs again.
  runner.fail_id.clear();
  runner.calls = 0;
  const ExecSummary b = execute(c, cases, s, runner, o);
  EXPECT_EQ(b.already_done, cases.size() - 1);
  EXPECT_EQ(b.done, 1u);
  EXPECT_EQ(runner.calls.load(), 1);
  EXPECT_EQ(s.finished().size(), cases.size());
  fs::remove_all(dir);
}

TEST(Execute, EachCaseGetsTheThresholdsFoundEarlierOnItsBed) {
  const std::string dir = fresh_dir("bedthr");
  const Campaign c = tiny_campaign(1);  // 2 beds x cohesions {0, 5}
  const ResultStore s = ResultStore::open_or_create(dir, c);
  const auto cases = enumerate_cases(c);
  ASSERT_EQ(cases.size(), 4u);
  ASSERT_EQ(cases[0].bed_key, cases[1].bed_key);
  // Records what each case was told, then runs the synthetic model.
  class Recorder final : public CaseRunner {
   public:
    std::string name() const override { return inner.name(); }
    CaseResult run(const CaseSpec& sp, const Campaign& cp, const CaseProgressFn& pr) override {
      {
        std::lock_guard<std::mutex> lk(mu);
        told[sp.id] = sp.same_bed_thresholds;
      }
      return inner.run(sp, cp, pr);
    }
    entrain::cal::testing::SyntheticTestRunner inner;
    std::mutex mu;
    std::map<std::string, std::vector<CaseSpec::BedThreshold>> told;
  } rec;
  rec.inner.fail_id = cases[1].id;  // the 5 G case of bed 0 fails the first time
  ExecOptions o;
  o.threads = 2;
  execute(c, cases, s, rec, o);
  const CaseResult r0 = s.load(cases[0].id);
  EXPECT_TRUE(rec.told.at(cases[0].id).empty());  // first on its bed: nothing known
  ASSERT_EQ(rec.told.at(cases[1].id).size(), 1u);
  EXPECT_EQ(rec.told.at(cases[1].id)[0].cohesion_G, 0.0);
  EXPECT_EQ(rec.told.at(cases[1].id)[0].u_star_t_m_s, r0.u_star_t_m_s);
  ASSERT_EQ(rec.told.at(cases[3].id).size(), 1u);  // the other bed's own 0 G threshold
  EXPECT_EQ(rec.told.at(cases[3].id)[0].u_star_t_m_s, s.load(cases[2].id).u_star_t_m_s);
  // Resumed: the 0 G case is not rerun, but its stored threshold still reaches the 5 G case,
  // bit for bit (so a resumed campaign searches exactly as an uninterrupted one).
  rec.inner.fail_id.clear();
  rec.told.clear();
  execute(c, cases, s, rec, o);
  EXPECT_EQ(rec.told.count(cases[0].id), 0u);
  ASSERT_EQ(rec.told.at(cases[1].id).size(), 1u);
  EXPECT_EQ(rec.told.at(cases[1].id)[0].u_star_t_m_s, r0.u_star_t_m_s);
  fs::remove_all(dir);
}

namespace {

// Runs the tiny campaign, fits it and writes the scheme; returns the scheme text.
std::string calibrated_scheme(const std::string& dir, fit::SchemeFit* sf_out = nullptr) {
  const Campaign c = tiny_campaign(4);
  const ResultStore s = ResultStore::open_or_create(dir, c);
  entrain::cal::testing::SyntheticTestRunner runner;
  ExecOptions o;
  o.threads = 2;
  execute(c, enumerate_cases(c), s, runner, o);
  const auto results = s.load_all();
  std::vector<fit::BedRecord> beds;
  for (const auto& r : results) beds.push_back(to_bed_record(r));
  const fit::SchemeFit sf = fit::fit_scheme(beds, fit_options_of(c));
  if (sf_out) *sf_out = sf;
  SchemeWriteInfo info{"entrain-calibrate test", "2026-12-12T15:00:00Z", s.hash(), ""};
  return scheme_json(sf, c, results, info).dump(2);
}

}  // namespace

TEST(Scheme, LoadsThroughTheCApiWithIntervalsAndCounts) {
  const std::string dir = fresh_dir("scheme");
  fit::SchemeFit sf;
  const std::string text = calibrated_scheme(dir, &sf);
  ASSERT_EQ(validate_with_runtime(text), "");
  entrain_scheme* sch = nullptr;
  entrain_error err{};
  ASSERT_EQ(entrain_scheme_load_buffer(text.data(), text.size(), &sch, &err), ENTRAIN_OK) << err.message;
  int mi = -1;
  ASSERT_EQ(entrain_scheme_material_index(sch, "sand", &mi, &err), ENTRAIN_OK);
  const auto& m = sf.materials[0];
  entrain_fit_info fi{};
  ASSERT_EQ(entrain_scheme_fit_info(sch, mi, "/rate/xi", &fi, &err), ENTRAIN_OK) << err.message;
  EXPECT_DOUBLE_EQ(fi.value, m.xi.value);
  EXPECT_DOUBLE_EQ(fi.ci95_lo, m.xi.ci.lo);
  EXPECT_DOUBLE_EQ(fi.ci95_hi, m.xi.ci.hi);
  EXPECT_EQ(fi.n, static_cast<std::int64_t>(m.xi.samples));
  ASSERT_EQ(entrain_scheme_fit_info(sch, mi, "/threshold/A_N", &fi, &err), ENTRAIN_OK) << err.message;
  EXPECT_DOUBLE_EQ(fi.value, m.A_N.value);
  // The truth of the synthetic runner lies in the intervals (coverage is tested in test_fit).
  EXPECT_NEAR(m.A_N.value, 0.111, 0.01);
  entrain_material_params mp{};
  ASSERT_EQ(entrain_scheme_material_params(sch, mi, &mp, &err), ENTRAIN_OK);
  EXPECT_NEAR(mp.speed_median_a_m_s, m.speed_median_a.value, 1e-12);
  EXPECT_NEAR(mp.speed_sigma_ln, m.speed_sigma_ln.value, 1e-12);
  EXPECT_NEAR(mp.alpha_median_rad, m.alpha_median_rad.value, 1e-12);
  // The scheme states its campaign's domain: the tiny campaign's diameters and cohesions and its
  // rate runs at 1.3, 1.8, 2.4 times each bed's threshold.
  entrain_domain dom{};
  ASSERT_EQ(entrain_scheme_domain(sch, mi, &dom, &err), ENTRAIN_OK);
  EXPECT_EQ(dom.known, 1);
  ASSERT_EQ(dom.n_diameters, 2);
  EXPECT_EQ(dom.diameters_m[0], 200e-6);
  EXPECT_EQ(dom.diameters_m[1], 300e-6);
  ASSERT_EQ(dom.n_F_phi_over_weight, 2);
  EXPECT_EQ(dom.F_phi_over_weight_max, 5.0);
  EXPECT_NEAR(dom.u_star_over_threshold_min, 1.3, 1e-12);
  EXPECT_NEAR(dom.u_star_over_threshold_max, 2.4, 1e-12);
  EXPECT_EQ(dom.u_star_min_m_s, m.domain.u_star_m_s.lo);
  EXPECT_GT(dom.u_star_max_m_s, dom.u_star_min_m_s);
  // Threshold through the C API = the fitted A_N times the Eq. 12 regressor.
  double ut = 0;
  ASSERT_EQ(entrain_threshold(sch, mi, 300e-6, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, 5.0, nullptr, &ut, &err), ENTRAIN_OK);
  EXPECT_NEAR(ut, m.A_N.value * fit::shao_lu_regressor(300e-6, 2650.0, 5.0, 1.225, 9.8), 1e-12);

  // Sampling reproduces the fitted distributions (KS against the fitted laws).
  const std::size_t n = 4000;
  const double u_star = 0.5;
  std::vector<double> us(n, u_star), d(n, 200e-6), u(n), v(n), w(n);
  entrain_options opt;
  entrain_options_init(&opt);
  entrain_batch batch{n, 1, 1000, 1, 0};
  size_t bad = 0;
  ASSERT_EQ(entrain_sample_launch(sch, mi, &opt, 42u, 0u, &batch, {us.data(), 1, 0}, {d.data(), 1, 0},
                                  {u.data(), 1, 0}, {v.data(), 1, 0}, {w.data(), 1, 0}, &bad, &err),
            ENTRAIN_OK)
      << err.message;
  EXPECT_EQ(bad, 0u);
  std::vector<double> speed(n), alpha(n), beta(n);
  for (std::size_t i = 0; i < n; ++i) {
    speed[i] = std::sqrt(u[i] * u[i] + v[i] * v[i] + w[i] * w[i]);
    alpha[i] = std::atan(w[i] / u[i]);
    beta[i] = std::atan(v[i] / u[i]);
  }
  const double med = m.speed_median_a.value + m.speed_median_b.value * u_star;
  const double sl = m.speed_sigma_ln.value;
  EXPECT_GT(fit::ks_test(speed, [&](double x) { return fit::lognormal_cdf(x, med, sl); }).p_value, 1e-3);
  // alpha is clamped to 90 deg by the sampler (docs/scheme-format.md): compare below 80 deg.
  const double am = m.alpha_median_rad.value, as = m.alpha_sigma_ln.value;
  const double cap = 80.0 * M_PI / 180.0;
  std::vector<double> alpha_below;
  for (double a : alpha)
    if (a < cap) alpha_below.push_back(a);
  const double Fcap = fit::lognormal_cdf(cap, am, as);
  EXPECT_GT(fit::ks_test(alpha_below, [&](double x) { return fit::lognormal_cdf(x, am, as) / Fcap; }).p_value, 1e-3);
  const double bm = m.beta_mean_rad.value, bs = m.beta_std_rad.value;
  EXPECT_GT(fit::ks_test(beta, [&](double x) { return fit::normal_cdf(x, bm, bs); }).p_value, 1e-3);
  // And it is not a test that always passes: a wrong median is rejected.
  EXPECT_LT(fit::ks_test(speed, [&](double x) { return fit::lognormal_cdf(x, 1.1 * med, sl); }).p_value, 1e-3);
  entrain_scheme_free(sch);
  fs::remove_all(dir);
}

TEST(Scheme, ProvenanceNamesProducerDateSettingsSeeds) {
  const std::string dir = fresh_dir("prov");
  const json j = json::parse(calibrated_scheme(dir));
  EXPECT_EQ(j["format"], "entrain-scheme");
  EXPECT_EQ(j["provenance"]["producer"], "entrain-calibrate test");
  EXPECT_EQ(j["provenance"]["date"], "2026-12-12T15:00:00Z");
  EXPECT_EQ(j["provenance"]["settings"]["preset"], "quick");
  EXPECT_EQ(j["provenance"]["settings"]["campaign"]["name"], "tiny");
  EXPECT_GE(j["provenance"]["seeds"].size(), 2u);
  EXPECT_EQ(j["provenance"]["seeds"][0], 7);
  // The cohesionless thresholds beside the published curves, with the DEM's ratio to each.
  const json& vs = j["provenance"]["settings"]["thresholds_vs_published"];
  ASSERT_FALSE(vs.empty());
  for (const json& e : vs) {
    EXPECT_EQ(e["material"], "sand");
    const double dem = e["dem_m_s"].get<double>();
    EXPECT_GT(dem, 0.0);
    for (const char* k : {"bagnold_1941_m_s", "iversen_white_1982_m_s", "shao_lu_2000_m_s"}) {
      const json& cv = e["curves"][k];
      EXPECT_NEAR(cv["dem_over_curve"].get<double>() * cv["value_m_s"].get<double>(), dem, 1e-12 * dem) << k;
    }
  }
  bool noted = false;
  for (const json& n : j["notes"]) noted = noted || n.get<std::string>().find("Iversen & White") != std::string::npos;
  EXPECT_TRUE(noted);
  const json& xi = j["materials"]["sand"]["rate"]["xi"];
  EXPECT_TRUE(xi.contains("ci95"));
  EXPECT_TRUE(xi.contains("n"));
  EXPECT_LE(xi["ci95"][0].get<double>(), xi["value"].get<double>());
  EXPECT_GE(xi["ci95"][1].get<double>(), xi["value"].get<double>());
  fs::remove_all(dir);
}

TEST(Report, WritesCsvFiguresAndSummary) {
  const std::string dir = fresh_dir("report");
  fit::SchemeFit sf;
  const json scheme = json::parse(calibrated_scheme(dir, &sf));
  const ResultStore s = ResultStore::open_existing(dir);
  const ReportSummary r = write_report(s, sf, scheme, (fs::path(dir) / "report").string());
  for (const char* f : {"fig2_threshold_vs_diameter.csv", "fig3_threshold_vs_cohesion.csv", "fig4_tcrit_vs_ustar.csv",
                        "fig6_rate_vs_ustar.csv", "fig6_eq13_curves.csv", "fig7a_speed_pdf.csv", "fig7b_speed_vs_ustar.csv",
                        "fig8a_alpha_pdf.csv", "fig8b_beta_pdf.csv", "summary.md"})
    EXPECT_TRUE(fs::exists(fs::path(dir) / "report" / f)) << f;
  std::ifstream md(r.summary_path);
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("Table 3: sand"), std::string::npos);
  // The first lines after the title: what the quick scheme is for and what it is not.
  const std::string head = text.substr(0, text.find("Campaign `"));
  EXPECT_NE(head.find("**What this scheme is for** (preset `quick`): " + preset_by_name("quick").purpose),
            std::string::npos) << head;
  EXPECT_EQ(head.find("overrides"), std::string::npos) << head;
  EXPECT_NE(head.find("It holds where its campaign measured (sand; d = 200, 300 um; F_phi = 0, 5 G)"), std::string::npos)
      << head;
  EXPECT_EQ(head.find("No bonded level was measured"), std::string::npos) << head;  // 5 G was
  EXPECT_NE(text.find("0.111"), std::string::npos);  // the seed's value beside the fit
  EXPECT_NE(text.find("0.62"), std::string::npos);
  EXPECT_NE(text.find(" ended at rest) |"), std::string::npos);  // the cost table's probe count
  // The domain of the scheme it reports on, as the scheme states it.
  EXPECT_NE(text.find("## Calibrated domain"), std::string::npos);
  EXPECT_NE(text.find("| sand | 200-300 um (200, 300) | 0-5 G (0, 5) | 1.3-2.4 |"), std::string::npos) << text;
  const bool gnuplot = std::system((gnuplot_program() + " --version > /dev/null 2>&1").c_str()) == 0;
  if (gnuplot) {
    EXPECT_EQ(r.png_written, r.figures.size());
    EXPECT_TRUE(fs::exists(fs::path(dir) / "report" / "fig6_rate_vs_ustar.png"));
  }
  fs::remove_all(dir);
}

// The between-bed scatter the rates criterion counts besides Poisson (docs/calibration.md,
// "Table 2 on the near-bed flow (the product's rerun)"): rates on an exact power have none;
// beds that alternate 20% above and below it at 2% Poisson sigma have a relative variance of
// about 0.2^2, which takes a 20% deviation inside 3 sqrt(Poisson^2 + v N^2) while it stays far
// outside 3 Poisson sigma, and leaves twice the rate outside; a point of two rates has none to
// measure; unsteady rates are left out.
TEST(Report, BetweenBedScatterIsTheRatesExcessVarianceAboutTheirPointsPower) {
  auto rate = [](double u, double n, double rel_sigma, bool steady) { return rate_record(u, n, rel_sigma * n, steady); };
  const auto power = fourth_power_rate;
  std::vector<CaseResult> results = sand_200um_results(3);
  const double us[] = {0.40, 0.42, 0.50, 0.52, 0.60, 0.62, 0.70, 0.72};
  for (double u : us) results[0].rates.push_back(rate(u, power(u), 0.02, true));
  results[1].cohesion_G = 2.0;
  for (std::size_t i = 0; i < 8; ++i) results[1].rates.push_back(rate(us[i], power(us[i]) * (i % 2 ? 0.8 : 1.2), 0.02, true));
  results[1].rates.push_back(rate(0.45, 5.0 * power(0.45), 0.02, false));  // not steady: left out
  results[2].cohesion_G = 10.0;
  for (double u : {0.4, 0.6}) results[2].rates.push_back(rate(u, power(u) * (u < 0.5 ? 1.3 : 0.7), 0.02, true));
  const Campaign c;
  const fit::SchemeFit sf;
  const auto scatter = report_parts::rate_point_scatter(report_parts::report_data(c, results, sf));
  ASSERT_EQ(scatter.size(), 3u);
  const auto& exact = scatter.at({"sand", 200e-6, 0.0});
  EXPECT_TRUE(exact.fitted);
  EXPECT_EQ(exact.rates, 8u);
  EXPECT_LT(exact.excess_relative_variance, 1e-6);
  EXPECT_NEAR(exact.law.b, 4.0, 1e-3);
  const auto& beds = scatter.at({"sand", 200e-6, 2.0});
  EXPECT_EQ(beds.rates, 8u);
  EXPECT_GT(beds.excess_relative_variance, 0.02);
  EXPECT_LT(beds.excess_relative_variance, 0.08);
  const double n = power(0.5), off = 0.2 * n, poisson = 0.02 * n;
  EXPECT_GT(off, 3.0 * poisson);
  EXPECT_LT(off, 3.0 * std::sqrt(poisson * poisson + beds.excess_relative_variance * n * n));
  EXPECT_GT(n, 3.0 * std::sqrt(poisson * poisson + beds.excess_relative_variance * n * n));  // twice the rate is not
  const auto& two = scatter.at({"sand", 200e-6, 10.0});
  EXPECT_EQ(two.rates, 2u);
  EXPECT_EQ(two.excess_relative_variance, 0.0);
}

// The report's rate ceiling fits a power of u* at each campaign point alone: rates on an exact
// power law are within 3 sigma, an outlier is not, a point with one u* cannot be fitted, and
// rates that are not steady are left out.
TEST(Report, RateCeilingFitsAPowerOfUStarAtEachPoint) {
  auto rate = [](double u, double n, double exposure, bool steady) {
    return rate_record(u, n, std::sqrt(n * exposure) / exposure, steady);
  };
  const auto power = fourth_power_rate;
  std::vector<CaseResult> results = sand_200um_results(3);
  for (double u : {0.4, 0.5, 0.6, 0.7}) results[0].rates.push_back(rate(u, power(u), 1e-3, true));
  results[0].rates.push_back(rate(0.55, 2.0 * power(0.55), 2e-5, true));  // 2x off, sigma 5%
  results[0].rates.push_back(rate(0.45, 10.0 * power(0.45), 1e-3, false)); // not steady: left out
  results[1].cohesion_G = 2.0;  // one u* only: no power to fit
  results[1].rates.push_back(rate(1.0, 1e8, 1e-3, true));
  results[2].cohesion_G = 2.0;
  results[2].rates.push_back(rate(1.0, 1.1e8, 1e-3, true));
  const Campaign c;
  const fit::SchemeFit sf;
  const report_parts::RateCeiling ceiling = report_parts::rate_ceiling(report_parts::report_data(c, results, sf));
  EXPECT_EQ(ceiling.groups, 1u);
  EXPECT_EQ(ceiling.groups_undetermined, 1u);
  EXPECT_EQ(ceiling.rates, 5u);
  EXPECT_EQ(ceiling.rates_within3, 4u);
  // One material: its tally is the whole; one |z| per fitted rate, the outlier's far out.
  ASSERT_EQ(ceiling.by_material.size(), 1u);
  EXPECT_EQ(ceiling.by_material.at("sand").rates_within3, 4u);
  ASSERT_EQ(ceiling.abs_z.size(), 5u);
  EXPECT_GT(*std::max_element(ceiling.abs_z.begin(), ceiling.abs_z.end()), 3.0);

  // A second material with rates exactly on their power (to the counts' rounding): counted apart, |z| ~0.
  std::vector<CaseResult> two = results;
  two.push_back(results[0]);
  two.back().material = "snow";
  two.back().rates.resize(4);
  const report_parts::RateCeiling c2 = report_parts::rate_ceiling(report_parts::report_data(c, two, sf));
  EXPECT_EQ(c2.groups, 2u);
  EXPECT_EQ(c2.rates, 9u);
  EXPECT_EQ(c2.by_material.at("snow").rates, 4u);
  EXPECT_EQ(c2.by_material.at("snow").rates_within3, 4u);
  EXPECT_LT(c2.by_material.at("snow").median_abs_z(), 1e-2);
  EXPECT_EQ(c2.by_material.at("sand").rates, 5u);
  EXPECT_EQ(c2.abs_z.size(), 9u);
  EXPECT_GT(c2.median_abs_z(), c2.by_material.at("snow").median_abs_z());
}

// An incomplete store (a campaign shipped as it runs) whose second material has no case yet
// still gets its report: the fit and the scheme hold the first material, and the figures name
// no form for the other.
TEST(Report, AnIncompleteStoreWithAMaterialNotYetRunStillReports) {
  const std::string dir = fresh_dir("report-incomplete");
  const Campaign c = tiny_sand_and_snow_campaign();
  const ResultStore s = ResultStore::open_or_create(dir, c);
  execute_some(c, s, [](const CaseSpec& k) { return k.material.name == "sand"; });
  const auto results = s.load_all();
  std::vector<fit::BedRecord> beds;
  for (const auto& r : results) beds.push_back(to_bed_record(r));
  const fit::SchemeFit sf = fit::fit_scheme(beds, fit_options_of(c));
  const json scheme = scheme_json(sf, c, results, SchemeWriteInfo{"entrain-calibrate test", "2026-12-22T08:30:00Z", s.hash(), ""});
  ASSERT_TRUE(scheme["materials"].contains("sand"));
  ASSERT_FALSE(scheme["materials"].contains("snow"));
  ReportSummary r;
  ASSERT_NO_THROW(r = write_report(s, sf, scheme, (fs::path(dir) / "report").string()));
  EXPECT_TRUE(fs::exists(r.summary_path));
  std::ifstream gp(fs::path(dir) / "report" / "fig2_threshold_vs_diameter.gp");
  const std::string script((std::istreambuf_iterator<char>(gp)), std::istreambuf_iterator<char>());
  EXPECT_NE(script.find("scheme: none"), std::string::npos);
  fs::remove_all(dir);
}

// A material of an incomplete store with one bed has no determined form; where another
// material's scheme is written with named forms (here a launch height other than 1 d), it is
// written in the seed's forms from the seed-form fit instead of failing the whole scheme.
TEST(Scheme, AMaterialWithTooFewBedsIsWrittenInTheSeedsFormsBesideNamedOnes) {
  const std::string dir = fresh_dir("scheme-one-bed");
  const Campaign c = tiny_sand_and_snow_campaign();
  const ResultStore s = ResultStore::open_or_create(dir, c);
  execute_some(c, s, [](const CaseSpec& k) {
    return k.material.name == "sand" || (k.repeat == 0 && k.diameter_m < 250e-6 && k.cohesion_G == 0.0);
  });
  std::vector<CaseResult> results = s.load_all();
  std::vector<fit::BedRecord> beds;
  for (CaseResult& r : results) {
    if (r.material == "sand") r.takeoff_criterion_height_d = 0.5;
    beds.push_back(to_bed_record(r));
  }
  const fit::SchemeFit sf = fit::fit_scheme(beds, fit_options_of(c));
  const fit::MaterialFit* snow = nullptr;
  for (const fit::MaterialFit& m : sf.materials)
    if (m.material == "snow") snow = &m;
  ASSERT_NE(snow, nullptr);
  ASSERT_FALSE(snow->forms.laws.empty());
  EXPECT_FALSE(snow->forms.selected(fit::Law::threshold).identifiable);
  for (SchemeForms forms : {SchemeForms::selected, SchemeForms::seed}) {
    json scheme;
    ASSERT_NO_THROW(scheme = scheme_json(sf, c, results, SchemeWriteInfo{"entrain-calibrate test", "2026-12-22T12:30:00Z", s.hash(), ""}, forms));
    const json& t = scheme["materials"]["snow"]["threshold"];
    EXPECT_EQ(t["form"], "jia-wang-eq12");
    EXPECT_DOUBLE_EQ(t["A_N"]["value"].get<double>(), snow->A_N.value);
    EXPECT_EQ(scheme["materials"]["snow"]["rate"]["form"], "shao-2008-eq13");
    EXPECT_EQ(scheme["materials"]["sand"]["launch_reference_height_d"], 0.5);
  }
  fs::remove_all(dir);
}

// Thresholds that no law follows (the tiny campaign's beds at 300 um and 5 G held 60% harder)
// select the threshold table: the writer writes its nodes, libentrain loads them, and a host's
// threshold at each node is that node's mean over its beds.
TEST(Scheme, AThresholdTableIsWrittenAndServedAtItsNodes) {
  const std::string dir = fresh_dir("scheme-threshold-table");
  const Campaign c = tiny_campaign(4);
  const ResultStore s = ResultStore::open_or_create(dir, c);
  execute_some(c, s, [](const CaseSpec&) { return true; });
  std::vector<CaseResult> results = s.load_all();
  std::vector<fit::BedRecord> beds;
  std::map<std::pair<double, double>, std::pair<double, int>> sum;  // (d, F) -> (sum u*t, beds)
  for (CaseResult& r : results) {
    if (r.diameter_m > 250e-6 && r.cohesion_G > 0.0) r.u_star_t_m_s *= 1.6;
    beds.push_back(to_bed_record(r));
    auto& v = sum[{r.diameter_m, r.cohesion_G}];
    v.first += r.u_star_t_m_s;
    v.second += 1;
  }
  const fit::SchemeFit sf = fit::fit_scheme(beds, fit_options_of(c));
  ASSERT_EQ(sf.materials[0].forms.selected(fit::Law::threshold).form, "threshold-table")
      << sf.materials[0].forms.laws[0].reason;
  const std::string text =
      scheme_json(sf, c, results, SchemeWriteInfo{"entrain-calibrate test", "2026-12-22T15:00:00Z", s.hash(), ""}).dump(2);
  ASSERT_EQ(validate_with_runtime(text), "");
  const json written = json::parse(text)["materials"]["sand"]["threshold"];
  EXPECT_EQ(written["form"], "threshold-table");
  ASSERT_EQ(written["nodes"].size(), 4u);
  EXPECT_TRUE(written["nodes"][0]["u_star_t_m_s"].contains("ci95"));
  entrain_scheme* sch = nullptr;
  entrain_error err{};
  ASSERT_EQ(entrain_scheme_load_buffer(text.data(), text.size(), &sch, &err), ENTRAIN_OK) << err.message;
  for (const auto& [node, v] : sum) {
    double ut = 0.0;
    ASSERT_EQ(entrain_threshold(sch, 0, node.first, ENTRAIN_COHESION_F_PHI_OVER_WEIGHT, node.second, nullptr, &ut, &err),
              ENTRAIN_OK)
        << err.message;
    EXPECT_NEAR(ut, v.first / v.second, 1e-12 * ut) << node.first << " m, " << node.second << " G";
  }
  entrain_scheme_free(sch);
  fs::remove_all(dir);
}

// A threshold study determines no scheme: its report still has the thresholds beside the
// published curves, and says there is no scheme.
TEST(Report, WithoutASchemeKeepsThresholdsAndPublishedCurves) {
  const std::string dir = fresh_dir("report-no-scheme");
  fit::SchemeFit sf;
  calibrated_scheme(dir, &sf);
  const ResultStore s = ResultStore::open_existing(dir);
  const ReportSummary r = write_report(s, sf, json(), (fs::path(dir) / "report").string());
  std::ifstream csv(fs::path(dir) / "report" / "fig2_threshold_vs_diameter.csv");
  std::string header;
  std::getline(csv, header);
  for (const char* k : {"bagnold_1941_m_s", "iversen_white_1982_m_s", "shao_lu_2000_m_s"})
    EXPECT_NE(header.find(k), std::string::npos) << k;
  EXPECT_TRUE(fs::exists(fs::path(dir) / "report" / "fig2_published_curves.csv"));
  EXPECT_FALSE(fs::exists(fs::path(dir) / "report" / "fig_scheme_vs_dem.csv"));
  std::ifstream md(r.summary_path);
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("Scheme: none"), std::string::npos);
  EXPECT_EQ(text.find("## Scheme vs DEM"), std::string::npos);
  fs::remove_all(dir);
}

// The first lines say where the campaign measured; a cohesionless campaign says its bonded
// thresholds are the seed's term, and one that overrides its preset says the preset's purpose
// is not a measurement of the run.
TEST(Report, FirstLinesSayWhatAnOverriddenCohesionlessCampaignIsNot) {
  const std::string dir = fresh_dir("report-purpose");
  json j = campaign_to_json(tiny_campaign(3));
  j["cohesions_G"] = {0};
  j["accuracy"] = {{"preset", "quick"}, {"overrides", {{"frozen_depth_d", 4}}}};
  const Campaign c = parse_campaign(j);
  const ResultStore s = ResultStore::open_or_create(dir, c);
  entrain::cal::testing::SyntheticTestRunner runner;
  execute(c, enumerate_cases(c), s, runner, ExecOptions{});
  std::vector<fit::BedRecord> beds;
  for (const auto& r : s.load_all()) beds.push_back(to_bed_record(r));
  const fit::SchemeFit sf = fit::fit_scheme(beds, fit_options_of(c));
  ::setenv("ENTRAIN_GNUPLOT", "/nonexistent/gnuplot", 1);  // the text is what is tested
  const ReportSummary r = write_report(s, sf, json(), (fs::path(dir) / "report").string());
  ::unsetenv("ENTRAIN_GNUPLOT");
  std::ifstream md(r.summary_path);
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  const std::string head = text.substr(0, text.find("Campaign `"));
  EXPECT_NE(head.find("overrides some of the preset's knobs"), std::string::npos) << head;
  EXPECT_NE(head.find("F_phi = 0 G); elsewhere its laws extrapolate. No bonded level was measured"), std::string::npos)
      << head;
  fs::remove_all(dir);
}

TEST(Report, MissingGnuplotIsAWarningNotAFailure) {
  const std::string dir = fresh_dir("nognuplot");
  fit::SchemeFit sf;
  const json scheme = json::parse(calibrated_scheme(dir, &sf));
  const ResultStore s = ResultStore::open_existing(dir);
  ::setenv("ENTRAIN_GNUPLOT", "/nonexistent/gnuplot", 1);
  const ReportSummary r = write_report(s, sf, scheme, (fs::path(dir) / "report").string());
  ::unsetenv("ENTRAIN_GNUPLOT");
  EXPECT_EQ(r.png_written, 0u);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings[0].find("gnuplot"), std::string::npos);
  EXPECT_GE(r.csv_written, 9u);
  EXPECT_TRUE(fs::exists(fs::path(dir) / "report" / "summary.md"));
  fs::remove_all(dir);
}

namespace {

// A case result's rates given both launch records (the last contact lower and flatter than the
// criterion's) and its probes a first broken bond each (bonded cases).
void add_launch_and_bond_records(CaseResult& r) {
  for (RateRecord& q : r.rates)
    for (TakeoffRecord& t : q.takeoffs) {
      t.has_last_contact = true;
      t.last_contact = {0.8 * t.speed_m_s, 0.5 * t.alpha_deg, t.beta_deg, t.time_s - 1e-4, 0.3, r.h_bed_m,
                        {1e-3, 2e-3, r.h_bed_m + 0.3 * r.diameter_m}, {0.1, 0.0, 0.05}};
    }
  r.probes.clear();
  for (int k = 0; k < 3; ++k) {
    ProbeRecord p;
    p.u_star_m_s = 0.2 + 0.1 * k;
    p.entrained = k == 2;
    p.first_takeoff_s = k == 2 ? 0.01 : -1.0;
    p.has_broken_bond = r.cohesion_G > 0.0;
    p.first_broken_bond = {k == 0 ? "shear" : "tension", {0.0, 0.0, 1.0}, 10.0 * k, 0.0, 0.8, 0.002 * (k + 1)};
    r.probes.push_back(p);
  }
}

}  // namespace

// The launch at last contact, the criterion height and the probes with their first broken bond
// go to disk and come back; results written before they were recorded still load.
TEST(Results, LaunchAndProbeRecordsRoundTripAndOlderResultsLoad) {
  CaseSpec c;
  c.id = "sand-d200um-c5G-r0";
  c.material = {"sand", 2650.0};
  c.diameter_m = 200e-6;
  c.cohesion_G = 5.0;
  CaseResult r = result_skeleton(c);
  r.runner = "dem";
  r.h_bed_m = 2e-3;
  RateRecord q;
  q.u_star_m_s = 0.5;
  q.takeoffs.push_back({0.4, 30.0, 2.0, 0.01});
  q.takeoffs.push_back({0.6, 20.0, -3.0, 0.02});
  r.rates.push_back(q);
  add_launch_and_bond_records(r);
  r.takeoff_criterion_height_d = 1.0;
  const json j = to_json(r);
  EXPECT_EQ(j["takeoff_criterion_height_d"].get<double>(), 1.0);
  EXPECT_EQ(j["rates"][0]["takeoffs"]["last_contact"]["speed_m_s"].size(), 2u);
  EXPECT_EQ(j["threshold"]["probes"][1]["first_broken_bond"]["mode"], "tension");
  const CaseResult back = case_result_from_json(j);
  ASSERT_EQ(back.rates[0].takeoffs.size(), 2u);
  const TakeoffRecord& t = back.rates[0].takeoffs[1];
  ASSERT_TRUE(t.has_last_contact);
  EXPECT_EQ(t.last_contact.speed_m_s, 0.8 * 0.6);
  EXPECT_EQ(t.last_contact.alpha_deg, 10.0);
  EXPECT_EQ(t.last_contact.position_m[2], r.rates[0].takeoffs[1].last_contact.position_m[2]);
  EXPECT_EQ(t.last_contact.velocity_m_s[2], 0.05);
  ASSERT_EQ(back.probes.size(), 3u);
  EXPECT_TRUE(back.probes[0].has_broken_bond);
  EXPECT_EQ(back.probes[0].first_broken_bond.mode, "shear");
  EXPECT_EQ(back.probes[2].first_broken_bond.from_vertical_deg, 20.0);
  EXPECT_TRUE(back.probes[2].entrained);
  EXPECT_EQ(to_json(back), j);
  // An older result: no last_contact, no probes, no criterion height.
  json old = j;
  old["rates"][0]["takeoffs"].erase("last_contact");
  old["threshold"].erase("probes");
  old.erase("takeoff_criterion_height_d");
  const CaseResult o = case_result_from_json(old);
  EXPECT_FALSE(o.rates[0].takeoffs[0].has_last_contact);
  EXPECT_TRUE(o.probes.empty());
  EXPECT_EQ(o.takeoff_criterion_height_d, 1.0);
  EXPECT_FALSE(to_json(o)["rates"][0]["takeoffs"].contains("last_contact"));
  // A column of the wrong length is an error naming it.
  json bad = j;
  bad["rates"][0]["takeoffs"]["last_contact"]["alpha_deg"] = {1.0};
  try {
    case_result_from_json(bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("last_contact"), std::string::npos) << e.what();
  }
}

// The report's "Launch at last contact" (both records' fits side by side, Fig. 7-8 analogues)
// and "How bonded beds fail" (the first broken bonds of the bonded cases' probes).
TEST(Report, LaunchAtLastContactAndHowBondedBedsFail) {
  const std::string dir = fresh_dir("report-launch");
  fit::SchemeFit sf;
  const json scheme = json::parse(calibrated_scheme(dir, &sf));
  const ResultStore s = ResultStore::open_existing(dir);
  for (CaseResult r : s.load_all()) {
    add_launch_and_bond_records(r);
    s.save(r);
  }
  const ReportSummary w = write_report(s, sf, scheme, (fs::path(dir) / "report").string());
  for (const char* f : {"fig7c_launch_speed_pdf.csv", "fig8c_launch_alpha_pdf.csv", "fig8d_launch_beta_pdf.csv"})
    EXPECT_TRUE(fs::exists(fs::path(dir) / "report" / f)) << f;
  if (std::system((gnuplot_program() + " --version > /dev/null 2>&1").c_str()) == 0) {
    EXPECT_EQ(w.png_written, w.figures.size());
    EXPECT_TRUE(fs::exists(fs::path(dir) / "report" / "fig8c_launch_alpha_pdf.png"));
  }
  std::ifstream md(w.summary_path);
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  const auto launch = text.find("## Launch at last contact");
  ASSERT_NE(launch, std::string::npos);
  EXPECT_NE(text.find("| sand | 200 | 0 | criterion (1 d) |", launch), std::string::npos);
  EXPECT_NE(text.find("| sand | 200 | 0 | last contact |", launch), std::string::npos);
  // The last contact's alpha median is half the criterion's (as the records were made).
  std::vector<fit::LaunchSample> crit, last;
  for (const auto& r : s.load_all())
    if (r.diameter_m == 200e-6 && r.cohesion_G == 0.0)
      for (const auto& q : r.rates)
        for (const auto& t : q.takeoffs) {
          crit.push_back({t.speed_m_s, t.alpha_deg, t.beta_deg});
          last.push_back({t.last_contact.speed_m_s, t.last_contact.alpha_deg, t.last_contact.beta_deg});
        }
  const fit::LaunchFits fc = fit::fit_launch_record(crit), fl = fit::fit_launch_record(last);
  EXPECT_NEAR(fl.alpha.median, 0.5 * fc.alpha.median, 1e-9 * fc.alpha.median);
  EXPECT_NE(text.find(g4(fl.alpha.median)), std::string::npos) << g4(fl.alpha.median);
  const auto bonds = text.find("## How bonded beds fail");
  ASSERT_NE(bonds, std::string::npos);
  // 4 repeats x 2 diameters of the 5 G cases, 3 probes each: 24 probes, 8 shear, 16 tension.
  EXPECT_NE(text.find("| all bonded | 24 | 24 | 16 | 8 | 0 |", bonds), std::string::npos);
  fs::remove_all(dir);
}

// Every campaign file the project ships parses, and every result store it ships opens with
// every case readable: a study or a scheme is only as reproducible as its inputs and its store.
TEST(Store, EveryShippedCampaignParsesAndEveryShippedStoreOpens) {
  std::size_t campaigns = 0, stores = 0;
  for (const auto& e : fs::recursive_directory_iterator(ENTRAIN_SOURCE_DIR "/campaigns")) {
    if (e.path().extension() != ".json") continue;
    EXPECT_NO_THROW(load_campaign(e.path().string())) << e.path();
    ++campaigns;
  }
  for (const auto& e : fs::recursive_directory_iterator(ENTRAIN_SOURCE_DIR "/data")) {
    if (e.path().filename() != "store.json") continue;
    const std::string dir = e.path().parent_path().string();
    try {
      const ResultStore s = ResultStore::open_existing(dir);
      std::vector<std::string> problems;
      EXPECT_FALSE(s.finished(&problems).empty()) << dir;
      EXPECT_TRUE(problems.empty()) << dir << ": " << (problems.empty() ? "" : problems.front());
    } catch (const std::exception& ex) {
      ADD_FAILURE() << dir << ": " << ex.what();
    }
    ++stores;
  }
  EXPECT_GE(campaigns, 50u);
  EXPECT_GE(stores, 40u);
}
