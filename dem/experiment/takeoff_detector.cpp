#include "dem/experiment/takeoff_detector.hpp"

namespace entrain::dem::experiment {

TakeoffDetector::TakeoffDetector(double diameter_m, double grain_volume_m3, BedHeight& bed_height,
                                 AeroDrag& drag, Sources sources, WindRun& run)
    : d_(diameter_m), grain_volume_(grain_volume_m3), bed_height_(bed_height), drag_(drag),
      src_(sources), run_(run) {}

TakeoffEvent TakeoffDetector::event_of(const ParticleStore& p, std::size_t i, double t) const {
  TakeoffEvent ev;
  ev.grain_id = p.id[i];
  ev.time_s = t;
  ev.position_m = {p.x[i], p.y[i], p.z[i]};
  ev.velocity_m_s = {p.vx[i], p.vy[i], p.vz[i]};
  ev.angular_velocity_rad_s = {p.wx[i], p.wy[i], p.wz[i]};
  ev.speed_m_s = norm(ev.velocity_m_s);
  ev.alpha_deg = takeoff_alpha_deg(ev.velocity_m_s);
  ev.beta_deg = takeoff_beta_deg(ev.velocity_m_s);
  ev.bonds_broken = src_.bonds.count(ev.grain_id);
  ev.path_length_m = src_.path.at_slot(i);
  ev.h_bed_m = bed_height_.value_m();
  ev.last_contact =
      src_.launch.launch_of_slot(i, {t, ev.position_m, ev.velocity_m_s, ev.h_bed_m,
                                     (ev.position_m.z - ev.h_bed_m) / d_});
  return ev;
}

bool TakeoffDetector::after_step(Engine& engine, const WindStep& step) {
  leaving_.clear();
  const ParticleStore& p = engine.particles();
  const double z_takeoff = bed_height_.value_m() + kTakeoffCriterionHeight_d * d_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.z[i] <= z_takeoff) continue;
    const TakeoffEvent ev = event_of(p, i, step.time_s);
    if (src_.trajectories)
      src_.trajectories->close(ev.grain_id, {step.time_s, p.x[i], p.y[i], p.z[i], ev.speed_m_s});
    run_.events.push_back(ev);
    leaving_.push_back(ev.grain_id);
  }
  if (!leaving_.empty()) remove_leaving(engine);
  return false;
}

void TakeoffDetector::remove_leaving(Engine& engine) {
  if (run_.first_takeoff_s < 0.0)
    run_.first_takeoff_s = run_.events[run_.events.size() - leaving_.size()].time_s;
  engine.remove_grains(leaving_);
  engine.clear_broken_bonds();  // bonds cut by the removal are not broken "on the way"
  for (auto id : leaving_) {
    bed_height_.remove_volume(grain_volume_);  // Eq. 11
    src_.bonds.forget(id);
  }
  drag_.set_h_bed(bed_height_.value_m());
}

}  // namespace entrain::dem::experiment
