#pragma once
// Simulation time as integer microseconds, so that multi-rate schedules never drift.

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace vfg {

/// Simulation time or duration in integer microseconds.
using TimeUs = std::int64_t;

/// Largest |seconds| SecondsToUs converts (about 31 700 years; integer microseconds hold 9.2e12 s).
inline constexpr double kMaxConvertibleSeconds = 1e12;

/// Seconds to microseconds, rounded to the nearest microsecond. Throws std::out_of_range for a
/// non-finite value or one beyond kMaxConvertibleSeconds (configuration readers range-check
/// their time fields first, so this is a backstop, never a silent overflow).
inline TimeUs SecondsToUs(double seconds) {
  if (!(std::abs(seconds) <= kMaxConvertibleSeconds))
    throw std::out_of_range("time " + std::to_string(seconds) +
                            " s cannot be held in integer microseconds");
  return static_cast<TimeUs>(std::llround(seconds * 1e6));
}

/// Microseconds to seconds.
inline double UsToSeconds(TimeUs us) { return static_cast<double>(us) * 1e-6; }

/// True if `seconds` is an exact whole number of microseconds (within 1 ns).
inline bool IsWholeMicroseconds(double seconds) {
  return std::abs(seconds * 1e6 - std::round(seconds * 1e6)) < 1e-3;
}

}  // namespace vfg
