#pragma once
// Results appear all at once, and only where vfgrasp may write them.
//
// Files are written into a hidden staging folder beside the target, which replaces the target
// only when complete: a failed or interrupted run leaves the previous result (if any) untouched
// and nothing that looks like a new result. Before anything runs, the target is checked: it may
// be new, an empty folder, or a previous result of the same command (recognised by the marker
// file kResultMarker that every result holds, or by the command's own signature file in results
// written before the marker existed). An existing file, or a folder vfgrasp did not write, is
// refused with a clear message (--force replaces a folder, never a file). Staging folders left
// by killed runs on this host are removed.

#include <filesystem>
#include <string>

namespace vfg::run {

/// Name of the marker file in every result folder; it holds the command that wrote the folder.
inline constexpr const char* kResultMarker = ".vfgrasp-result";

/// What an output folder is for: the command that writes it, and the file that identified its
/// results before the marker existed (empty if none).
struct OutputKind {
  std::string command;         ///< e.g. "run", "render", "dataset", "bench sim"
  std::string signature_file;  ///< e.g. "manifest.json"
};

/// `out` as an absolute, normalised folder path (a trailing '/' is dropped); a symbolic link to a
/// folder is followed (results go into the folder it leads to, the link stays). Throws
/// vfg::Error for an empty path, one without a folder name ("/", ".." at the root), a relative
/// path when the current folder was deleted, and a link that leads nowhere, to a file or round
/// in a loop.
std::filesystem::path NormalizeOutputPath(const std::filesystem::path& out);

/// Throws vfg::Error unless `target` may be (re)written as a `kind` result: it does not exist,
/// is an empty folder, or holds a result of the same command; with `force` any folder.
void CheckOutputTarget(const std::filesystem::path& target, const OutputKind& kind, bool force);

/// Prepares a folder that several processes fill together (sweep and dataset shards, resumed in
/// place): `target` is checked (CheckOutputTarget without force), created, and marked as a `kind`
/// result. The marker is written beside the folder and renamed into it, so another process never
/// sees the folder holding anything but a whole marker (a temporary file inside it, or a marker
/// being truncated, read as "a folder vfgrasp did not write" to a shard starting at that moment).
void PrepareSharedOutputDir(const std::filesystem::path& target, const OutputKind& kind);

/// Removes `.NAME.partial-HOST-PID` / `.NAME.old-HOST-PID` folders beside `target` left by
/// processes of this host that no longer exist. Returns how many were removed. NAME is the
/// folder's name, or where a side name would pass NAME_MAX (255 bytes) its start, '~' and a hash
/// of the whole name.
int RemoveStaleStaging(const std::filesystem::path& target);

/// Makes SIGINT, SIGTERM and SIGHUP remove this process's staging folders before it dies of the
/// signal (exit status 130, 143, 129 in a shell); a signal during Commit() waits for the result
/// to be whole in its place. The CLI calls it at start; without it (Python), the next run into
/// the same folder removes them.
void RemoveStagingOnStopSignals();

class StagedOutputDir {
 public:
  /// Checks `target` (CheckOutputTarget), removes stale staging folders, and prepares a fresh
  /// staging folder holding the marker (the target's parent is created if needed).
  StagedOutputDir(const std::filesystem::path& target, const OutputKind& kind, bool force = false);
  /// Removes the staging folder unless Commit() was called.
  ~StagedOutputDir();
  StagedOutputDir(const StagedOutputDir&) = delete;
  StagedOutputDir& operator=(const StagedOutputDir&) = delete;

  /// Where to write files now.
  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& target() const { return target_; }
  /// Replaces `target` with the staging folder (checking the target again first).
  void Commit();

 private:
  std::filesystem::path target_;
  OutputKind kind_;
  bool force_ = false;
  std::filesystem::path staging_;
  bool committed_ = false;
  int signal_slot_ = -1;  // where a stop signal finds the staging folder
};

}  // namespace vfg::run
