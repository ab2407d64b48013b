#pragma once
// The version string written into every manifest (project version + git revision at build time).

#include <string>

namespace vfg::app {

std::string VersionString();

}  // namespace vfg::app
