#include "dem/experiment/rate_measurement.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "dem/core/error.hpp"
#include "dem/experiment/run_stops.hpp"
#include "dem/experiment/steadiness.hpp"

namespace entrain::dem::experiment {

namespace {

// No take-off at all: rate 0 over the whole run, one-count scale as its uncertainty.
void rate_without_takeoff(RateResult& r, double area) {
  r.window_start_s = 0.0;
  r.window_end_s = r.run.duration_s;
  r.rate_uncertainty_per_m2_s = 1.0 / (area * r.run.duration_s);
  r.steady = true;
  r.steadiness_p_value = 1.0;
}

// The window's steadiness test and block counts.
void test_steadiness(RateResult& r, const std::vector<TakeoffEvent>& events, int blocks) {
  const Steadiness st = steadiness_of(events, r.window_start_s, r.window_end_s, blocks);
  r.block_counts = st.block_counts;
  r.steadiness_p_value = st.p_value;
  r.steady = st.steady;
}

// A run stopped at its target count N: the window ends in the step of its N-th take-off.
// For a Poisson process of rate lambda the time T from the window's start to the N-th event is
// Gamma(N, lambda), so E[N / T] = lambda N / (N - 1): counting to N and dividing by T
// overestimates. (N - 1) / T is unbiased, with standard deviation lambda / sqrt(N - 2).
// Given T, the N - 1 earlier events are uniform over the window, so the steadiness test takes
// the events before the last step, not the one that ended the run (always in the last block).
// The steady window's start: the transient after the first take-off, under a ramp no earlier than
// the transient after the ramp's end.
double window_start_of(const WindRun& run, const CaseSpec& s) {
  return steady_window_start_s(run.first_takeoff_s, s.wind_ramp_s, s.rate_transient_s);
}

void rate_at_target(RateResult& r, const CaseSpec& s, double area) {
  r.window_start_s = window_start_of(r.run, s);
  r.window_end_s = r.run.events.back().time_s;
  const double T = r.window_end_s - r.window_start_s;
  if (!(T > 0.0)) return;
  std::vector<TakeoffEvent> before_end;
  for (const TakeoffEvent& ev : r.run.events) {
    if (ev.time_s < r.window_start_s) continue;
    ++r.count_in_window;
    if (ev.time_s < r.window_end_s) before_end.push_back(ev);
  }
  test_steadiness(r, before_end, s.rate_blocks);
  const CountStoppedRate q = count_stopped_rate(s.rate_target_takeoffs, T, area);
  r.rate_per_m2_s = q.rate_per_m2_s;
  r.rate_uncertainty_per_m2_s = q.uncertainty_per_m2_s;
}

void rate_in_window(RateResult& r, const CaseSpec& s, double area) {
  if (r.run.ended_at_target) {
    rate_at_target(r, s, area);
    return;
  }
  r.window_start_s = window_start_of(r.run, s);
  r.window_end_s = r.run.duration_s;
  if (r.run.ended_eroded) {
    // A bed lifted faster than the transient lasts: the window keeps at least the second
    // half of the eroded grains (from the take-off that brought the bed down by half the
    // allowed depth), start-up included, rather than nothing.
    const TakeoffEvent& half = r.run.events[(r.run.events.size() - 1) / 2];
    r.window_start_s = std::min(r.window_start_s, half.time_s);
  }
  const double T = r.window_end_s - r.window_start_s;
  if (!(T > 0.0)) return;
  const Steadiness st = steadiness_of(r.run.events, r.window_start_s, r.window_end_s, s.rate_blocks);
  r.count_in_window = st.count;
  r.block_counts = st.block_counts;
  const double n = static_cast<double>(st.count);
  r.rate_per_m2_s = n / (area * T);
  r.rate_uncertainty_per_m2_s = std::sqrt(std::max(n, 1.0)) / (area * T);
  r.steadiness_p_value = st.p_value;
  r.steady = st.steady;
}

// Trajectories of the run, as CSV and VTK, named by u*.
void write_trajectories(const CaseSpec& s, double u_star, const std::vector<Trajectory>& tr) {
  std::error_code ec;
  std::filesystem::create_directories(s.trajectory_dir, ec);
  if (ec) throw RuntimeError("cannot create trajectory_dir " + s.trajectory_dir + ": " + ec.message());
  char tag[64];
  std::snprintf(tag, sizeof tag, "trajectories-u%.4f", u_star);
  const std::string base = (std::filesystem::path(s.trajectory_dir) / tag).string();
  write_trajectories_csv(base + ".csv", tr);
  write_trajectories_vtk(base + ".vtk", tr);
}

}  // namespace

CountStoppedRate count_stopped_rate(std::int64_t target, double window_s, double area_m2) {
  const double n = static_cast<double>(target);
  CountStoppedRate q;
  q.rate_per_m2_s = (n - 1.0) / (area_m2 * window_s);
  q.uncertainty_per_m2_s = q.rate_per_m2_s / std::sqrt(std::max(n - 2.0, 1.0));
  return q;
}

RateResult measure_rate(const CaseSpec& s, const PreparedBed& bed, double u_star,
                        const ProgressFn& progress) {
  validate_case_spec(s);
  WindRunOptions o;
  o.duration_s = s.wind_ramp_s + s.rate_duration_s;  // the duration counts from the ramp's end
  o.max_erosion_m = s.rate_max_erosion_d * s.diameter_m;
  o.target_takeoffs = s.rate_target_takeoffs;
  o.target_not_before_s = s.wind_ramp_s;
  o.target_delay_s = s.rate_transient_s;
  RateResult r;
  r.u_star_m_s = u_star;
  r.run = run_wind(s, bed, u_star, o, progress);
  r.t_crit_s = r.run.first_takeoff_s;
  const double area = s.box_x_d * s.box_y_d * s.diameter_m * s.diameter_m;
  r.block_counts.assign(static_cast<std::size_t>(s.rate_blocks), 0);
  if (r.run.first_takeoff_s < 0.0)
    rate_without_takeoff(r, area);
  else
    rate_in_window(r, s, area);
  if (s.trajectory_sample > 0 && !r.run.trajectories.empty())
    write_trajectories(s, u_star, r.run.trajectories);
  return r;
}

}  // namespace entrain::dem::experiment
