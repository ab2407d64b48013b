#pragma once
// Simulation time as integer microseconds, so that multi-rate schedules never drift.

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace vfg {

/// Simulation time or duration in integer microseconds.
using TimeUs = std::int64_t;

/// Seconds to microseconds, rounded to the nearest microsecond.
inline TimeUs SecondsToUs(double seconds) { return static_cast<TimeUs>(std::llround(seconds * 1e6)); }

/// Microseconds to seconds.
inline double UsToSeconds(TimeUs us) { return static_cast<double>(us) * 1e-6; }

/// True if `seconds` is an exact whole number of microseconds (within 1 ns).
inline bool IsWholeMicroseconds(double seconds) {
  return std::abs(seconds * 1e6 - std::round(seconds * 1e6)) < 1e-3;
}

}  // namespace vfg
