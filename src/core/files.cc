#include "core/files.h"

#include <fmt/format.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

#include "core/error.h"

namespace vfg {

namespace fs = std::filesystem;

std::string WriteFailure(const fs::path& file) {
  const int error = errno;
  struct rlimit limit = {};
  if (error == EFBIG && ::getrlimit(RLIMIT_FSIZE, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
    return fmt::format(
        "{}: cannot be written: {} (files may have at most {} bytes here: ulimit -f)",
        file.string(), std::strerror(error), limit.rlim_cur);
  if (error == 0)
    return fmt::format("{}: cannot be written (check the permissions and free space)",
                       file.string());
  return fmt::format("{}: cannot be written: {}", file.string(), std::strerror(error));
}

void CheckBelowFileSizeLimit(const fs::path& file) {
  struct rlimit limit = {};
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec || ::getrlimit(RLIMIT_FSIZE, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY ||
      size < limit.rlim_cur)
    return;
  errno = EFBIG;
  throw Error(WriteFailure(file));
}

std::string ReadFileBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(fmt::format("{}: cannot be read", file.string()));
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void WriteFileAtomically(const fs::path& file, const std::string& bytes) {
  const fs::path tmp =
      file.parent_path() / fmt::format(".{}.tmp-{}", file.filename().string(), ::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << bytes;
    out.close();
    if (!out) {
      const std::string failure = WriteFailure(file);
      std::error_code ignored;
      fs::remove(tmp, ignored);
      throw Error(failure);
    }
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw Error(fmt::format("{}: cannot be written: {}", file.string(), ec.message()));
  }
}

}  // namespace vfg
