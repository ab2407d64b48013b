#include "run/output_dir.h"

#include <dirent.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <limits.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/files.h"

namespace vfg::run {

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

// The longest tail a side name adds to its stem: ".partial-HOST-PID" or the marker's
// ".vfgrasp-result.tmp-PID" (a pid has at most 10 digits).
std::size_t SideTailBytes() {
  return std::max(std::strlen(".partial--") + HostName().size(),
                  std::strlen(kResultMarker) + std::strlen(".tmp-")) +
         10;
}

// FNV-1a: a hash that every build and host computes alike (stale side folders are found by it).
std::uint64_t StableHash(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

// The NAME of the side names ".NAME.KIND-HOST-PID" of `target`: its folder name, or, where that
// would make a side name longer than NAME_MAX bytes, the name's start and a hash of all of it.
std::string SideStem(const fs::path& target) {
  const std::string name = target.filename().string();
  const std::size_t room = NAME_MAX - 1 - SideTailBytes();
  if (name.size() <= room) return name;
  std::size_t keep = room - 17;  // "~" and 16 hex digits
  while (keep > 0 && (static_cast<unsigned char>(name[keep]) & 0xC0) == 0x80) --keep;  // UTF-8
  return fmt::format("{}~{:016x}", name.substr(0, keep), StableHash(name));
}

// ".NAME.KIND-HOST-PID" beside the target.
fs::path SideFolder(const fs::path& target, const char* kind, long pid) {
  return target.parent_path() /
         fmt::format(".{}.{}-{}-{}", SideStem(target), kind, HostName(), pid);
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

// Folders a stop signal removes: the staging folders of this process (and, while a commit
// removes it, the previous result). Filled and read without locks, as a signal handler may read
// it at any moment: a slot is claimed (1), its path written, then published (2).
struct RemoveOnSignal {
  std::atomic<int> state{0};
  char path[PATH_MAX] = {};
};
std::array<RemoveOnSignal, 16> g_remove_on_signal;
std::atomic<int> g_committing{0};      // Commit()s under way: a stop signal waits for them
std::atomic<int> g_pending_signal{0};  // a stop signal that arrived during a commit

// The slot that now holds `dir`, or -1 (none free, or a path too long: the next run removes it).
int Register(const fs::path& dir) {
  const std::string text = dir.string();
  if (text.size() >= PATH_MAX) return -1;
  for (std::size_t i = 0; i < g_remove_on_signal.size(); ++i) {
    RemoveOnSignal& slot = g_remove_on_signal[i];
    int free = 0;
    if (!slot.state.compare_exchange_strong(free, 1)) continue;
    std::memcpy(slot.path, text.c_str(), text.size() + 1);
    slot.state = 2;
    return static_cast<int>(i);
  }
  return -1;
}

void Unregister(int* slot) {
  if (*slot >= 0) g_remove_on_signal[static_cast<std::size_t>(*slot)].state = 0;
  *slot = -1;
}

// Removes `name` in the folder `dir_fd` and everything under it, with async-signal-safe calls only
// (depth-first; a folder that other threads still fill is tried again).
void RemoveTreeAt(int dir_fd, const char* name, int depth) {
  if (::unlinkat(dir_fd, name, 0) == 0 || errno == ENOENT || depth > 32) return;
  for (int pass = 0; pass < 3; ++pass) {
    const int fd = ::openat(dir_fd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) return;
    alignas(dirent64) char buffer[2048];
    for (ssize_t n; (n = ::getdents64(fd, buffer, sizeof(buffer))) > 0;) {
      for (ssize_t at = 0; at < n;) {
        const auto* entry = reinterpret_cast<const dirent64*>(buffer + at);
        at += entry->d_reclen;
        if (std::strcmp(entry->d_name, ".") != 0 && std::strcmp(entry->d_name, "..") != 0)
          RemoveTreeAt(fd, entry->d_name, depth + 1);
      }
    }
    ::close(fd);
    if (::unlinkat(dir_fd, name, AT_REMOVEDIR) == 0 || errno != ENOTEMPTY) return;
  }
}

void RemoveRegistered() {
  for (RemoveOnSignal& slot : g_remove_on_signal)
    if (slot.state == 2) RemoveTreeAt(AT_FDCWD, slot.path, 0);
}

// Removes the folders, then dies of the signal as if there were no handler (the shell's 130 or
// 143; a sweep sees its child stopped by the signal).
[[noreturn]] void DieOfSignal(int sig) {
  RemoveRegistered();
  struct sigaction default_action = {};
  default_action.sa_handler = SIG_DFL;
  sigemptyset(&default_action.sa_mask);
  ::sigaction(sig, &default_action, nullptr);
  sigset_t unblock;
  sigemptyset(&unblock);
  sigaddset(&unblock, sig);
  ::pthread_sigmask(SIG_UNBLOCK, &unblock, nullptr);
  ::raise(sig);
  ::_exit(128 + sig);  // not reached
}

void OnStopSignal(int sig) {
  if (g_committing > 0) {
    g_pending_signal = sig;  // the commit finishes, then dies of it
    return;
  }
  DieOfSignal(sig);
}

// `p` (absolute, normal), or the folder it leads to if it is a symbolic link to a folder; a link
// that leads nowhere, to a file or round in a loop is refused.
fs::path FollowOutputLink(const fs::path& p, const fs::path& given) {
  std::error_code ec;
  const fs::file_status link = fs::symlink_status(p, ec);
  if (ec && ec != std::errc::no_such_file_or_directory)
    throw vfg::Error(
        fmt::format("--out '{}' cannot be used: {}{}", given.string(), ec.message(),
                    ec == std::errc::too_many_symbolic_link_levels
                        ? " (a symbolic link on the way leads round in a loop: fix or remove it)"
                        : ""));
  if (!fs::is_symlink(link)) return p;
  const fs::file_status status = fs::status(p, ec);
  if (ec == std::errc::too_many_symbolic_link_levels)
    throw vfg::Error(fmt::format(
        "--out '{}' is a symbolic link that leads round in a loop: fix or remove the link, or "
        "choose another --out",
        given.string()));
  std::error_code read_ec;
  const std::string to = fs::read_symlink(p, read_ec).string();
  if (ec || !fs::exists(status))
    throw vfg::Error(fmt::format(
        "--out '{}' is a symbolic link to '{}', which does not exist: create that folder, or "
        "choose another --out",
        given.string(), to));
  if (!fs::is_directory(status))
    throw vfg::Error(fmt::format(
        "--out '{}' is a symbolic link to '{}', which is not a folder: vfgrasp writes a folder "
        "of results and does not replace files (choose another --out)",
        given.string(), to));
  const fs::path folder = fs::canonical(p, ec);
  if (ec)
    throw vfg::Error(fmt::format("--out '{}' cannot be used: {}", given.string(), ec.message()));
  return folder;  // results go into the folder the link leads to; the link stays
}

}  // namespace

fs::path NormalizeOutputPath(const fs::path& out) {
  if (out.empty()) throw vfg::Error("--out is empty: give the folder the results should go to");
  std::error_code ec;
  fs::path p = fs::absolute(out, ec);
  if (ec)
    throw vfg::Error(fmt::format(
        "--out '{}' is relative, and the current folder cannot be found ({}): it was deleted "
        "or moved; change to an existing folder, or give an absolute --out",
        out.string(), ec.message()));
  p = p.lexically_normal();
  if (p.filename().empty()) p = p.parent_path();  // "results/x/" -> "results/x"
  if (p.filename().empty() || p.filename() == "." || p.filename() == ".." || p == p.root_path())
    throw vfg::Error(fmt::format("--out '{}' does not name a folder", out.string()));
  return FollowOutputLink(p, out);
}

void CheckOutputTarget(const fs::path& target, const OutputKind& kind, bool force) {
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(target, ec);
  if (ec && ec != std::errc::no_such_file_or_directory)
    throw vfg::Error(fmt::format("--out '{}' cannot be used: {}", target.string(), ec.message()));
  if (ec || !fs::exists(status)) return;
  if (fs::is_symlink(status))
    throw vfg::Error(fmt::format(
        "--out '{}' is a symbolic link: give the folder it leads to (or a new folder) as --out",
        target.string()));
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
  const fs::path tmp = target.parent_path() /
                       fmt::format(".{}{}.tmp-{}", SideStem(target), kResultMarker, ::getpid());
  {  // written whole beside the folder (WriteFileAtomically would add a second side name)
    std::ofstream marker(tmp, std::ios::binary | std::ios::trunc);
    marker << kind.command << '\n';
    marker.close();
    if (!marker) {
      const std::string failure = WriteFailure(target / kResultMarker);
      fs::remove(tmp, ec);
      throw vfg::Error(failure);
    }
  }
  fs::rename(tmp, target / kResultMarker, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw vfg::Error(
        fmt::format("{}: cannot be written: {}", (target / kResultMarker).string(), ec.message()));
  }
}

int RemoveStaleStaging(const fs::path& target) {
  const std::string prefix = fmt::format(".{}.", SideStem(target));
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

void RemoveStagingOnStopSignals() {
  struct sigaction action = {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(sig, &action, nullptr);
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
  signal_slot_ = Register(staging_);
  if (!fs::create_directories(staging_, ec) || ec)
    throw vfg::Error(fmt::format("cannot create '{}': {}", staging_.string(), ec.message()));
  std::ofstream marker(staging_ / kResultMarker);
  marker << kind_.command << '\n';
  marker.close();
  if (!marker)
    throw vfg::Error(fmt::format("cannot write in '{}': check the permissions and free space",
                                 staging_.string()));
}

StagedOutputDir::~StagedOutputDir() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
  Unregister(&signal_slot_);
}

void StagedOutputDir::Commit() {
  CheckOutputTarget(target_, kind_, force_);
  std::error_code ec;
  const fs::path old = SideFolder(target_, "old", ::getpid());
  // A stop signal now waits until the result is whole in its place.
  ++g_committing;
  const auto commit = [&] {
    if (fs::exists(target_)) {
      fs::rename(target_, old, ec);
      if (ec)
        throw vfg::Error(fmt::format("cannot replace '{}': {}", target_.string(), ec.message()));
    }
    fs::rename(staging_, target_, ec);
    if (ec) {
      std::error_code ignored;
      fs::rename(old, target_, ignored);  // the previous result back in its place
      throw vfg::Error(
          fmt::format("cannot move results to '{}': {}", target_.string(), ec.message()));
    }
  };
  try {
    commit();
  } catch (...) {
    --g_committing;
    throw;
  }
  committed_ = true;
  Unregister(&signal_slot_);
  int old_slot = Register(old);
  --g_committing;
  if (const int sig = g_pending_signal.exchange(0); sig != 0 && g_committing == 0) DieOfSignal(sig);
  fs::remove_all(old, ec);
  Unregister(&old_slot);
}

}  // namespace vfg::run
