#include "dem/experiment/deep_grains.hpp"

namespace entrain::dem::experiment {

void DeepGrains::settle(Engine& engine) {
  update(engine, bed_height_.value_m());
  update(engine, bed_height_.value_m());  // the second call parks what the first froze
}

bool DeepGrains::after_step(Engine& engine, const WindStep& step) {
  if ((step.index + 1) % every_ == 0) update(engine, bed_height_.value_m());
  return false;
}

// Parked grains now inside the support layer come back, frozen.
void DeepGrains::bring_back(Engine& engine, double park_below) {
  for (std::size_t k = 0; k < parked_.size();) {
    if (parked_[k].position_m.z >= park_below) {
      GrainInit g = parked_[k];
      g.frozen = true;
      g.id = 0;
      mine_.insert(engine.add_grain(g));
      parked_[k] = parked_.back();
      parked_.pop_back();
    } else {
      ++k;
    }
  }
}

void DeepGrains::update(Engine& engine, double h_bed) {
  const double freeze_below = h_bed - depth_;
  const double park_below = freeze_below - support_;
  bring_back(engine, park_below);
  const ParticleStore& p = engine.particles();
  std::vector<std::uint64_t> park, freeze, thaw;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool mine = owns(p.id[i]);
    if (park_ && p.z[i] < park_below && mine) {
      park.push_back(p.id[i]);
      GrainInit g;
      g.radius_m = p.radius[i];
      g.position_m = {p.x[i], p.y[i], p.z[i]};
      parked_.push_back(g);
    } else if (p.z[i] < freeze_below && !mine) {
      freeze.push_back(p.id[i]);
    } else if (p.z[i] >= freeze_below && mine) {
      thaw.push_back(p.id[i]);
    }
  }
  for (auto id : freeze) {
    if (sleep_) sleep_->forget(id);  // a sleeper the layer reached is the layer's now
    engine.set_frozen(id, true);
    mine_.insert(id);
  }
  for (auto id : thaw) {
    engine.set_frozen(id, false);
    mine_.erase(id);
  }
  for (auto id : park) mine_.erase(id);
  // Only grains the layer froze are parked, so a grain frozen in this call is parked at the next one:
  // nothing moving ever loses a partner.
  if (!park.empty()) engine.remove_grains(park);
}

}  // namespace entrain::dem::experiment
