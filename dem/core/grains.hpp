// The engine's per-grain columns: the public particle store plus the positions at the last
// neighbour rebuild, declared once in ENTRAIN_GRAIN_COLUMNS. Adding, removing, permuting,
// saving and loading grains all walk this one list (for_each_column, push_row), so a new column
// is one line here. The list's order is the state file's order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "dem/core/particles.hpp"

namespace entrain::dem {

// clang-format off
#define ENTRAIN_GRAIN_COLUMNS(X)                                                           \
  X(id) X(radius) X(mass) X(inv_mass) X(inertia) X(inv_inertia)                            \
  X(x) X(y) X(z) X(vx) X(vy) X(vz) X(wx) X(wy) X(wz) X(fx) X(fy) X(fz) X(tx) X(ty) X(tz)   \
  X(x_ref) X(y_ref) X(z_ref) X(frozen)
// clang-format on

struct Grains : ParticleStore {
  std::vector<double> x_ref, y_ref, z_ref;  ///< positions at the last neighbour rebuild, m
};

/// f(column) for every column of g, in the list's order.
template <class G, class F>
void for_each_column(G& g, F&& f) {
#define ENTRAIN_COLUMN_CALL(name) f(g.name);
  ENTRAIN_GRAIN_COLUMNS(ENTRAIN_COLUMN_CALL)
#undef ENTRAIN_COLUMN_CALL
}

/// One grain's value in every column.
struct GrainRow {
#define ENTRAIN_COLUMN_FIELD(name) std::decay_t<decltype(Grains::name)>::value_type name{};
  ENTRAIN_GRAIN_COLUMNS(ENTRAIN_COLUMN_FIELD)
#undef ENTRAIN_COLUMN_FIELD
};

inline void push_row(Grains& g, const GrainRow& r) {
#define ENTRAIN_COLUMN_PUSH(name) g.name.push_back(r.name);
  ENTRAIN_GRAIN_COLUMNS(ENTRAIN_COLUMN_PUSH)
#undef ENTRAIN_COLUMN_PUSH
}

/// Keep the entries whose to[i] >= 0, in order (a removal).
template <class T>
void compact(std::vector<T>& v, const std::vector<std::int64_t>& to) {
  std::size_t k = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (to[i] >= 0) v[k++] = v[i];
  v.resize(k);
}

/// v[new] = v[perm[new]].
template <class V>
void permute(V& v, const std::vector<std::int32_t>& perm) {
  V t(perm.size());
  for (std::size_t k = 0; k < perm.size(); ++k) t[k] = v[perm[k]];
  v.swap(t);
}

}  // namespace entrain::dem
