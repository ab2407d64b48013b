#include "cosim/keyframes.h"

#include <fmt/format.h>

namespace vfg::cosim {

void CheckKeyframeTimes(FieldChecker& c, const char* key, const std::vector<double>& times) {
  for (std::size_t i = 1; i < times.size(); ++i)
    c.Require(times[i] > times[i - 1], fmt::format("{}[{}].t", key, i),
              fmt::format("keyframe times must increase (previous t = {})", times[i - 1]));
}

}  // namespace vfg::cosim
