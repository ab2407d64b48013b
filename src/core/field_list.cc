#include "core/field_list.h"

#include <cmath>

namespace vfg {

bool FieldRule::Admits(double v) const {
  if (std::isnan(v)) return false;
  const bool above = lo_open ? v > lo : v >= lo;
  const bool below = hi_open ? v < hi : v <= hi;
  return above && below;
}

std::string FieldRule::Reason() const {
  std::string reason;
  if (std::isinf(hi))
    reason = fmt::format("must be {} {}", lo_open ? ">" : ">=", FormatNumber(lo));
  else if (std::isinf(lo))
    reason = fmt::format("must be {} {}", hi_open ? "<" : "<=", FormatNumber(hi));
  else
    reason = fmt::format("must be in {}{}, {}{}", lo_open ? "(" : "[", FormatNumber(lo),
                         FormatNumber(hi), hi_open ? ")" : "]");
  if (*unit) reason += fmt::format(" {}", unit);
  if (*note) reason += fmt::format(" ({})", note);
  return reason;
}

}  // namespace vfg
