// Threading threshold of the engine's per-grain loops.
#pragma once

#include <cstddef>

namespace entrain::dem {

/// Per-grain loops (kicks, drift, packing, walls) run threaded only above this many grains: a
/// parallel region costs microseconds, far more than these loops over a small system.
constexpr std::size_t kParallelMin = 4096;

}  // namespace entrain::dem
