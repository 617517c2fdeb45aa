// FNV-1a, 64 bit: the one string hash behind campaign ids, seeds derived from names and cache
// keys. Stable across platforms and releases (a stored id or seed depends on it).
#pragma once

#include <cstdint>
#include <string_view>

namespace entrain::common {

inline std::uint64_t fnv1a64(std::string_view s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace entrain::common
