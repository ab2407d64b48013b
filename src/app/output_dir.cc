#include "app/output_dir.h"

#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/files.h"

namespace vfg::app {

namespace fs = std::filesystem;

namespace {

std::string HostName() {
  char name[256] = {};
  if (::gethostname(name, sizeof(name) - 1) != 0) return "host";
  std::string host(name);
  for (char& c : host)
    if (c == '/' || c == '-') c = '_';
  return host.empty() ? "host" : host;
}

// ".NAME.KIND-HOST-PID" beside the target.
fs::path SideFolder(const fs::path& target, const char* kind, long pid) {
  return target.parent_path() /
         fmt::format(".{}.{}-{}-{}", target.filename().string(), kind, HostName(), pid);
}

bool ProcessAlive(long pid) {
  return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM);
}

std::string ReadSmallFile(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The command that wrote `dir`, from its marker; empty if there is none.
std::string MarkerCommand(const fs::path& dir) {
  std::string text = ReadSmallFile(dir / kResultMarker);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

}  // namespace

fs::path NormalizeOutputPath(const fs::path& out) {
  if (out.empty()) throw vfg::Error("--out is empty: give the folder the results should go to");
  fs::path p = fs::absolute(out).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();  // "results/x/" -> "results/x"
  if (p.filename().empty() || p.filename() == "." || p.filename() == ".." || p == p.root_path())
    throw vfg::Error(fmt::format("--out '{}' does not name a folder", out.string()));
  return p;
}

void CheckOutputTarget(const fs::path& target, const OutputKind& kind, bool force) {
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(target, ec);
  if (ec || !fs::exists(status)) return;
  if (!fs::is_directory(status))
    throw vfg::Error(fmt::format(
        "--out '{}' is an existing file, not a folder: vfgrasp writes a folder of results and "
        "does not replace files (remove it or choose another --out)",
        target.string()));
  if (force || fs::is_empty(target, ec)) return;
  if (MarkerCommand(target) == kind.command) return;
  if (!fs::exists(target / kResultMarker) && !kind.signature_file.empty() &&
      fs::is_regular_file(target / kind.signature_file))
    return;  // a result of this command from before the marker existed
  const std::string other = MarkerCommand(target);
  throw vfg::Error(fmt::format(
      "--out '{}' is a folder that {}; it would be replaced. Choose another --out, or add "
      "--force to replace it",
      target.string(),
      other.empty() ? fmt::format("vfgrasp did not write (no {} marker)", kResultMarker)
                    : fmt::format("holds a result of 'vfgrasp {}', not of 'vfgrasp {}'", other,
                                  kind.command)));
}

void PrepareSharedOutputDir(const fs::path& target, const OutputKind& kind) {
  CheckOutputTarget(target, kind, false);
  std::error_code ec;
  fs::create_directories(target, ec);
  if (ec) throw vfg::Error(fmt::format("cannot create '{}': {}", target.string(), ec.message()));
  if (fs::exists(target / kResultMarker)) return;
  const fs::path tmp =
      target.parent_path() /
      fmt::format(".{}{}.tmp-{}", target.filename().string(), kResultMarker, ::getpid());
  WriteFileAtomically(tmp, kind.command + "\n");
  fs::rename(tmp, target / kResultMarker, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw vfg::Error(
        fmt::format("{}: cannot be written: {}", (target / kResultMarker).string(), ec.message()));
  }
}

int RemoveStaleStaging(const fs::path& target) {
  const std::string prefix = fmt::format(".{}.", target.filename().string());
  const std::string host = fmt::format("-{}-", HostName());
  int removed = 0;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(target.parent_path(), ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    if (rest.rfind(fmt::format("partial{}", host), 0) != 0 &&
        rest.rfind(fmt::format("old{}", host), 0) != 0)
      continue;
    const std::string pid_text = rest.substr(rest.rfind('-') + 1);
    char* end = nullptr;
    const long pid = std::strtol(pid_text.c_str(), &end, 10);
    if (pid_text.empty() || *end != '\0' || ProcessAlive(pid)) continue;
    std::error_code rm;
    fs::remove_all(e.path(), rm);
    if (!rm) ++removed;
  }
  return removed;
}

StagedOutputDir::StagedOutputDir(const fs::path& target, const OutputKind& kind, bool force)
    : target_(NormalizeOutputPath(target)), kind_(kind), force_(force) {
  CheckOutputTarget(target_, kind_, force_);
  std::error_code ec;
  // The current folder and those above it hold the user's files (and this process): a result
  // replaces neither, --force or not (--out . or .. once replaced the current folder).
  const fs::path here = fs::weakly_canonical(fs::current_path(ec), ec);
  const fs::path there = fs::weakly_canonical(target_, ec);
  if (!ec &&
      std::mismatch(there.begin(), there.end(), here.begin(), here.end()).first == there.end())
    throw vfg::Error(fmt::format(
        "--out '{}' is the current folder or one above it: a result would replace it; name a "
        "folder of results, e.g. --out results/NAME",
        target.string()));
  fs::create_directories(target_.parent_path(), ec);
  if (ec)
    throw vfg::Error(
        fmt::format("cannot create '{}': {}", target_.parent_path().string(), ec.message()));
  RemoveStaleStaging(target_);
  staging_ = SideFolder(target_, "partial", ::getpid());
  fs::remove_all(staging_, ec);
  if (!fs::create_directories(staging_, ec) || ec)
    throw vfg::Error(fmt::format("cannot create '{}': {}", staging_.string(), ec.message()));
  std::ofstream marker(staging_ / kResultMarker);
  marker << kind_.command << '\n';
  if (!marker)
    throw vfg::Error(fmt::format("cannot write in '{}': check the permissions and free space",
                                 staging_.string()));
}

StagedOutputDir::~StagedOutputDir() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

void StagedOutputDir::Commit() {
  CheckOutputTarget(target_, kind_, force_);
  std::error_code ec;
  const fs::path old = SideFolder(target_, "old", ::getpid());
  if (fs::exists(target_)) {
    fs::rename(target_, old, ec);
    if (ec)
      throw vfg::Error(fmt::format("cannot replace '{}': {}", target_.string(), ec.message()));
  }
  fs::rename(staging_, target_, ec);
  if (ec)
    throw vfg::Error(
        fmt::format("cannot move results to '{}': {}", target_.string(), ec.message()));
  committed_ = true;
  fs::remove_all(old, ec);
}

}  // namespace vfg::app
