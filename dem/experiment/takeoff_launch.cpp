#include "dem/experiment/takeoff_launch.hpp"

#include <algorithm>
#include <tuple>

namespace entrain::dem::experiment {

LaunchTracker::LaunchTracker(double diameter_m, const BedHeight& bed_height)
    : d_(diameter_m), band_m_(kLaunchBandBelow_d * diameter_m), bed_height_(bed_height) {}

void LaunchTracker::sync(const ParticleStore& p) {
  const std::size_t n = p.size();
  if (n == ids_.size() && std::equal(ids_.begin(), ids_.end(), p.id.begin())) return;
  std::vector<std::tuple<std::uint64_t, std::uint8_t, GrainState>> old;
  for (std::size_t k = 0; k < ids_.size(); ++k)
    if (phase_[k] != unseen) old.emplace_back(ids_[k], phase_[k], launch_[k]);
  std::sort(old.begin(), old.end(),
            [](const auto& a, const auto& b) { return std::get<0>(a) < std::get<0>(b); });
  ids_.assign(p.id.begin(), p.id.end());
  phase_.assign(n, unseen);
  launch_.assign(n, GrainState{});
  for (std::size_t i = 0; i < n; ++i) {
    const auto it = std::lower_bound(old.begin(), old.end(), ids_[i],
                                     [](const auto& a, std::uint64_t id) { return std::get<0>(a) < id; });
    if (it == old.end() || std::get<0>(*it) != ids_[i]) continue;
    phase_[i] = std::get<1>(*it);
    launch_[i] = std::get<2>(*it);
  }
}

bool LaunchTracker::after_step(Engine& engine, const WindStep& step) {
  const ParticleStore& p = engine.particles();
  sync(p);
  engine.contact_counts(contacts_);
  const double h_bed = bed_height_.value_m();
  const double z_low = h_bed - band_m_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.frozen[i] || p.z[i] <= z_low) continue;
    if (contacts_[i] > 0) {
      phase_[i] = touching;
    } else if (phase_[i] != free_flight) {
      phase_[i] = free_flight;
      launch_[i] = {step.time_s, {p.x[i], p.y[i], p.z[i]}, {p.vx[i], p.vy[i], p.vz[i]}, h_bed,
                    (p.z[i] - h_bed) / d_};
    }
  }
  return false;
}

GrainState LaunchTracker::launch_of_slot(std::size_t i, const GrainState& now) const {
  if (i < phase_.size() && phase_[i] == free_flight) return launch_[i];
  return now;
}

}  // namespace entrain::dem::experiment
