#pragma once
// The version string written into every manifest (project version + git revision at build time).

#include <string>

namespace vfg::run {

std::string VersionString();

}  // namespace vfg::run
