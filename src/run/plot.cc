#include "run/plot.h"

#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cstdlib>

extern char** environ;

namespace vfg::run {

std::filesystem::path SourceRoot() {
  if (const char* env = std::getenv("VFGRASP_SOURCE_ROOT")) return env;
  return VFGRASP_SOURCE_ROOT;
}

std::string RunPlotScript(const std::string& script, const std::vector<std::string>& args) {
  const std::filesystem::path path = SourceRoot() / "experiments" / "plots" / script;
  if (!std::filesystem::exists(path))
    return fmt::format("plot script '{}' not found", path.string());
  const std::string python = "/usr/bin/python3";
  std::vector<std::string> argv_store = {python, path.string()};
  argv_store.insert(argv_store.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_store) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
    return "cannot start /usr/bin/python3";
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return "waiting for the plot script failed";
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return fmt::format("{} failed (exit status {})", script, WEXITSTATUS(status));
  return "";
}

}  // namespace vfg::run
