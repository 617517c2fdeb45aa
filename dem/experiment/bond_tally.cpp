#include "dem/experiment/bond_tally.hpp"

namespace entrain::dem::experiment {

bool BondTally::after_step(Engine& engine, const WindStep&) {
  for (const BrokenBond& b : engine.broken_bonds()) {
    if (b.mode == BondBreak::removal) continue;
    ++broken_[b.id_a];
    ++broken_[b.id_b];
  }
  engine.clear_broken_bonds();
  return false;
}

int BondTally::count(std::uint64_t id) const {
  const auto it = broken_.find(id);
  return it == broken_.end() ? 0 : it->second;
}

}  // namespace entrain::dem::experiment
