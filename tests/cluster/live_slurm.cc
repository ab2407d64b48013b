#include "live_slurm.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <thread>

#include "app/subprocess.h"

namespace vfg::testing {

namespace fs = std::filesystem;

namespace {

std::string Read(const fs::path& file) {
  std::ifstream in(file);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string Tail(const fs::path& file, std::size_t bytes = 1500) {
  const std::string text = Read(file);
  return text.size() > bytes ? "..." + text.substr(text.size() - bytes) : text;
}

// A TCP port on 127.0.0.1 that nothing listens on now.
int FreePort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof(addr);
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0)
    throw std::runtime_error("live Slurm: no free TCP port on 127.0.0.1");
  ::close(fd);
  return ntohs(addr.sin_port);
}

// The short host name: slurmd looks itself up in slurm.conf under it.
std::string HostName() {
  char name[256] = {};
  ::gethostname(name, sizeof(name) - 1);
  const std::string host(name);
  return host.substr(0, host.find('.'));
}

std::string SlurmConf(const fs::path& root, const std::string& host) {
  const unsigned cpus = std::max(1u, std::thread::hardware_concurrency());
  const std::string r = root.string();
  return fmt::format(
      "# A private single-node cluster for vfgrasp's live Slurm test.\n"
      "ClusterName=vfgrasp-test\n"
      "SlurmctldHost={host}(127.0.0.1)\n"
      "SlurmctldPort={ctld_port}\nSlurmdPort={d_port}\n"
      "SlurmUser=root\nSlurmdUser=root\n"
      "AuthType=auth/munge\nCredType=cred/munge\nAuthInfo=socket={r}/munge.sock\n"
      "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
      "JobAcctGatherType=jobacct_gather/none\nMpiDefault=none\n"
      "SelectType=select/cons_tres\nSelectTypeParameters=CR_CPU\n"
      "ReturnToService=2\nSlurmdParameters=config_overrides\n"
      "MinJobAge=3600\nKillWait=10\n"
      "StateSaveLocation={r}/state\nSlurmdSpoolDir={r}/spool\n"
      "SlurmctldPidFile={r}/slurmctld.pid\nSlurmdPidFile={r}/slurmd.pid\n"
      "SlurmctldLogFile={r}/log/slurmctld.log\nSlurmdLogFile={r}/log/slurmd.log\n"
      "NodeName={host} NodeAddr=127.0.0.1 CPUs={cpus} State=UNKNOWN\n"
      "PartitionName=test Nodes={host} Default=YES MaxTime=INFINITE State=UP\n",
      fmt::arg("host", host), fmt::arg("ctld_port", FreePort()), fmt::arg("d_port", FreePort()),
      fmt::arg("r", r), fmt::arg("cpus", cpus));
}

// Stops the cluster by pid: the daemons of the pid files, then every process that carries the
// cluster's marker in its environment (job steps and their processes), TERM and at last KILL.
// With --watch it first waits for its standard input (the test process's pipe) to close.
std::string StopScript(const fs::path& root) {
  return fmt::format(R"(#!/bin/bash
root='{root}'
if [ "$1" = --watch ]; then shift; while read -r _; do :; done; fi
spare="$1"
marked() {{  # pid: does it carry this cluster's marker?
  local var
  while IFS= read -r -d '' var; do
    [ "$var" = "VFGRASP_LIVE_SLURM=$root" ] && return 0
  done 2>/dev/null < "/proc/$1/environ"
  return 1
}}
members() {{
  local p
  for p in /proc/[0-9]*; do
    p=${{p#/proc/}}
    [ "$p" = "$$" ] || [ "$p" = "$BASHPID" ] || [ "$p" = "$spare" ] && continue
    marked "$p" && echo "$p"
  done
}}
for name in slurmd slurmctld munged; do
  pid=''; read -r pid < "$root/$name.pid" 2>/dev/null
  [ -n "$pid" ] && marked "$pid" && kill -TERM "$pid" 2>/dev/null
done
for signal in TERM TERM TERM TERM TERM KILL KILL; do
  sleep 0.5
  list=$(members)
  [ -z "$list" ] && exit 0
  kill -$signal $list 2>/dev/null
done
exit 0
)",
                     fmt::arg("root", root.string()));
}

bool Exited(pid_t pid, int* status) { return ::waitpid(pid, status, WNOHANG) == pid; }

std::string DescribeExit(int status) {
  return WIFEXITED(status) ? fmt::format("exited with {}", WEXITSTATUS(status))
                           : fmt::format("died of signal {}", WTERMSIG(status));
}

}  // namespace

LiveSlurm::LiveSlurm(const fs::path& root) : root_(root) {
  if (::geteuid() != 0)
    throw std::runtime_error(
        "live Slurm: slurmd must run as root (it starts jobs as their user); run the tests as "
        "root, as .ci/run does");
  if (fs::exists(root_)) throw std::runtime_error("live Slurm: " + root_.string() + " exists");
  for (const char* d : {"state", "spool", "log"}) fs::create_directories(root_ / d);
  {
    std::ifstream random("/dev/urandom", std::ios::binary);
    std::string key(1024, '\0');
    random.read(key.data(), static_cast<std::streamsize>(key.size()));
    std::ofstream(root_ / "munge.key", std::ios::binary) << key;
    ::chmod((root_ / "munge.key").c_str(), 0400);
  }
  std::ofstream(root_ / "slurm.conf") << SlurmConf(root_, HostName());
  std::ofstream(root_ / "stop.sh") << StopScript(root_);
  ::setenv("SLURM_CONF", (root_ / "slurm.conf").c_str(), 1);
  ::setenv("VFGRASP_LIVE_SLURM", root_.c_str(), 1);

  // The watchdog: stops the cluster when the test process is gone, however it went.
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("live Slurm: pipe failed");
  const std::string script = (root_ / "stop.sh").string(), me = std::to_string(::getpid());
  watchdog_ = ::fork();
  if (watchdog_ == 0) {
    ::setsid();  // outlives a kill of the test's process group
    ::dup2(fds[0], STDIN_FILENO);
    ::execl("/bin/bash", "bash", script.c_str(), "--watch", me.c_str(), nullptr);
    ::_exit(127);
  }
  ::close(fds[0]);
  watchdog_pipe_ = fds[1];

  const std::string r = root_.string();
  try {
    const pid_t munged = StartDaemon(
        "munged", {"/usr/sbin/munged", "--foreground", "--force", "--socket=" + r + "/munge.sock",
                   "--key-file=" + r + "/munge.key", "--log-file=" + r + "/log/munged.log",
                   "--pid-file=" + r + "/munged.pid", "--seed-file=" + r + "/munged.seed"});
    WaitForDaemon("munged", munged, root_ / "munge.sock", 15);
    WaitForDaemon("slurmctld", StartDaemon("slurmctld", {"/usr/sbin/slurmctld", "-D"}),
                  root_ / "slurmctld.pid", 30);
    WaitForDaemon("slurmd", StartDaemon("slurmd", {"/usr/sbin/slurmd", "-D"}), root_ / "slurmd.pid",
                  30);
    WaitForIdleNode(60);
  } catch (...) {
    Stop();
    throw;
  }
}

LiveSlurm::~LiveSlurm() { Stop(); }

pid_t LiveSlurm::StartDaemon(const std::string& name, const std::vector<std::string>& argv) {
  const std::string out = (root_ / "log" / (name + ".out")).string();
  std::vector<std::string> store = argv;
  std::vector<char*> args;
  for (std::string& a : store) args.push_back(a.data());
  args.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);
    const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  if (pid < 0) throw std::runtime_error("live Slurm: fork failed for " + name);
  daemons_.push_back(pid);
  return pid;
}

void LiveSlurm::WaitForDaemon(const std::string& name, pid_t pid, const fs::path& ready,
                              double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (!fs::exists(ready)) {
    if (Exited(pid, &status))
      throw std::runtime_error(fmt::format(
          "live Slurm: {} {} at start:\n{}\n{}", name, DescribeExit(status),
          Tail(root_ / "log" / (name + ".out")), Tail(root_ / "log" / (name + ".log"))));
    if (std::chrono::steady_clock::now() > deadline)
      throw std::runtime_error(
          fmt::format("live Slurm: {} not ready after {} s:\n{}", name, timeout_s, LogTails()));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

void LiveSlurm::WaitForIdleNode(double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  std::string state;
  while (std::chrono::steady_clock::now() < deadline) {
    state = Client({"sinfo", "--noheader", "--format=%T"});
    if (state.rfind("idle", 0) == 0) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  throw std::runtime_error(fmt::format("live Slurm: the node is '{}', not idle, after {} s:\n{}",
                                       state, timeout_s, LogTails()));
}

void LiveSlurm::Stop() {
  if (stopped_) return;
  stopped_ = true;
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string script = (root_ / "stop.sh").string(), me = std::to_string(::getppid());
    ::execl("/bin/bash", "bash", script.c_str(), me.c_str(), nullptr);
    ::_exit(127);
  }
  int status = 0;
  if (pid > 0) ::waitpid(pid, &status, 0);
  for (pid_t d : daemons_) ::waitpid(d, &status, 0);
  if (watchdog_pipe_ >= 0) ::close(watchdog_pipe_);
  if (watchdog_ > 0) ::waitpid(watchdog_, &status, 0);
  ::unsetenv("VFGRASP_LIVE_SLURM");
}

std::string LiveSlurm::Client(const std::vector<std::string>& argv) const {
  const app::ProcessResult r = app::RunProcess(argv);
  if (!r.started) throw std::runtime_error("live Slurm: cannot run " + argv.front());
  if (r.exit_code != 0)
    throw std::runtime_error(fmt::format("live Slurm: {} failed (exit {}): {}{}", argv.front(),
                                         r.exit_code, r.err, r.out));
  return r.out;
}

void LiveSlurm::WaitUntilIdle(double timeout_s) const {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  std::string queue;
  while (std::chrono::steady_clock::now() < deadline) {
    queue = Client({"squeue", "--noheader", "--format=%i %T %R"});
    if (queue.empty()) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  throw std::runtime_error(fmt::format("live Slurm: jobs still queued after {} s:\n{}\n{}",
                                       timeout_s, queue, LogTails()));
}

std::string LiveSlurm::JobState(const std::string& job) const {
  const std::string text = Client({"scontrol", "--oneliner", "show", "job", job});
  const std::size_t at = text.find("JobState=");
  if (at == std::string::npos) return "";
  const std::size_t from = at + 9;
  return text.substr(from, text.find_first_of(" \n", from) - from);
}

std::string LiveSlurm::LogTails() const {
  std::string text;
  for (const char* name : {"munged", "slurmctld", "slurmd"})
    for (const char* ext : {".out", ".log"})
      if (const fs::path f = root_ / "log" / (std::string(name) + ext); fs::exists(f))
        text += fmt::format("--- {}:\n{}\n", f.filename().string(), Tail(f, 800));
  return text;
}

}  // namespace vfg::testing
