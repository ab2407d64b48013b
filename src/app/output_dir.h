#pragma once
// Results appear all at once: files are written into a hidden staging folder beside the target,
// which replaces the target only when complete. A failed or interrupted run leaves the previous
// result (if any) untouched and nothing that looks like a new result.

#include <filesystem>

namespace vfg::app {

class StagedOutputDir {
 public:
  /// Prepares a fresh staging folder for `target` (its parent is created if needed).
  explicit StagedOutputDir(const std::filesystem::path& target);
  /// Removes the staging folder unless Commit() was called.
  ~StagedOutputDir();
  StagedOutputDir(const StagedOutputDir&) = delete;
  StagedOutputDir& operator=(const StagedOutputDir&) = delete;

  /// Where to write files now.
  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& target() const { return target_; }
  /// Replaces `target` with the staging folder.
  void Commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

}  // namespace vfg::app
