#pragma once
// Whole-file reads and writes that other processes may watch: a file written with
// WriteFileAtomically appears with all its bytes or not at all (a temporary file beside it,
// renamed over it), so a reader on a shared folder never sees half of it.

#include <filesystem>
#include <string>

namespace vfg {

/// "FILE: cannot be written: REASON" for a write that just failed, the reason from errno (a file
/// size limit, ulimit -f, is named with its size; SIGXFSZ must be ignored for writes to fail).
std::string WriteFailure(const std::filesystem::path& file);

/// Throws vfg::Error if `file` reached the file size limit (ulimit -f): it was cut off there by a
/// writer that does not report failed writes (OpenCV's video writer).
void CheckBelowFileSizeLimit(const std::filesystem::path& file);

/// The file's bytes. Throws vfg::Error naming the file if it cannot be read.
std::string ReadFileBytes(const std::filesystem::path& file);

/// Writes exactly `bytes` to `file` through `.NAME.tmp-PID` beside it, then renames it over
/// `file`. Throws vfg::Error naming the file on failure (and leaves no temporary file).
void WriteFileAtomically(const std::filesystem::path& file, const std::string& bytes);

}  // namespace vfg
