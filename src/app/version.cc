#include "app/version.h"

namespace vfg::app {

std::string VersionString() { return VFGRASP_VERSION; }

}  // namespace vfg::app
