#include "app/output_dir.h"

#include <fmt/format.h>
#include <unistd.h>

#include "core/error.h"

namespace vfg::app {

namespace fs = std::filesystem;

StagedOutputDir::StagedOutputDir(const fs::path& target) : target_(fs::absolute(target)) {
  std::error_code ec;
  fs::create_directories(target_.parent_path(), ec);
  if (ec)
    throw vfg::Error(fmt::format("cannot create '{}': {}", target_.parent_path().string(),
                                 ec.message()));
  staging_ = target_.parent_path() /
             fmt::format(".{}.partial-{}", target_.filename().string(), ::getpid());
  fs::remove_all(staging_, ec);
  if (!fs::create_directories(staging_, ec) || ec)
    throw vfg::Error(fmt::format("cannot create '{}': {}", staging_.string(), ec.message()));
}

StagedOutputDir::~StagedOutputDir() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

void StagedOutputDir::Commit() {
  std::error_code ec;
  const fs::path old = target_.parent_path() /
                       fmt::format(".{}.old-{}", target_.filename().string(), ::getpid());
  if (fs::exists(target_)) {
    fs::rename(target_, old, ec);
    if (ec) throw vfg::Error(fmt::format("cannot replace '{}': {}", target_.string(), ec.message()));
  }
  fs::rename(staging_, target_, ec);
  if (ec) throw vfg::Error(fmt::format("cannot move results to '{}': {}", target_.string(), ec.message()));
  committed_ = true;
  fs::remove_all(old, ec);
}

}  // namespace vfg::app
