// The one bracketing rule of entrain's tables (common/rate_table.hpp, common/threshold_table.hpp):
// where a value sits among a table's strictly increasing keys.
#pragma once

#include <cstddef>

namespace entrain::common {

// The pair of entries that brackets x (the end pair outside them) and x's fraction between
// them; one entry gives (0, 0, 0).
template <class Key>
inline void table_bracket(std::size_t n, const Key& key, double x, std::size_t& i0, std::size_t& i1, double& f) {
  i0 = i1 = 0;
  f = 0.0;
  if (n < 2) return;
  i1 = 1;
  while (i1 + 1 < n && key(i1) < x) ++i1;
  i0 = i1 - 1;
  f = (x - key(i0)) / (key(i1) - key(i0));
}

}  // namespace entrain::common
