// Errors thrown by the DEM engine. The library never aborts, exits or prints: bad input and
// runtime failures (over-large time step, a grain outrunning the neighbour skin) are reported
// as exceptions whose message names the field or grain and the allowed range.
#pragma once

#include <stdexcept>
#include <string>

namespace entrain::dem {

/// Invalid configuration or API argument (bad scene value, unknown id, ...).
class ConfigError : public std::invalid_argument {
 public:
  explicit ConfigError(const std::string& what) : std::invalid_argument(what) {}
};

/// The simulation cannot continue faithfully (a grain moved more than the skin in one step,
/// a non-finite value appeared, a state file is corrupt). The engine state is left as it was
/// at the end of the failing step.
class RuntimeError : public std::runtime_error {
 public:
  explicit RuntimeError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace entrain::dem
