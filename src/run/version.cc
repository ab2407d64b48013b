#include "run/version.h"

namespace vfg::run {

std::string VersionString() { return VFGRASP_VERSION; }

}  // namespace vfg::run
