#pragma once
// A private single-node Slurm cluster for one test process: munged, slurmctld and slurmd from
// Debian, configured in a fresh folder (keys, sockets, state, spool, logs, pid files), with
// SLURM_CONF pointing there for the daemons and for every client the test runs. Nothing of the
// machine's own Slurm or munge is used or touched.
//
// The daemons stop by pid when the cluster is destroyed, and also when the test process dies
// any other way (a crash, a kill): a watchdog process waits for the test process to go and then
// runs the same stop script — which ends the daemons named in the pid files and every process
// that carries the cluster's marker in its environment (the jobs' processes included).

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace vfg::testing {

class LiveSlurm {
 public:
  /// Starts the cluster under `root` (created; must not exist). Throws std::runtime_error with
  /// the daemon's own output when one does not start, or when the node is not idle in 60 s.
  explicit LiveSlurm(const std::filesystem::path& root);
  ~LiveSlurm();
  LiveSlurm(const LiveSlurm&) = delete;
  LiveSlurm& operator=(const LiveSlurm&) = delete;

  /// Stops every daemon and job process of the cluster (by pid) and waits for them to go.
  void Stop();

  /// Runs a Slurm client command (sinfo, squeue, scontrol, scancel ...); returns its stdout.
  /// Throws std::runtime_error with its stderr when it fails.
  std::string Client(const std::vector<std::string>& argv) const;

  /// Waits until no job is pending or running; throws after `timeout_s` with squeue's view and
  /// the daemons' log tails.
  void WaitUntilIdle(double timeout_s) const;

  /// The state of a job or array task ("COMPLETED", "CANCELLED", ...), from scontrol.
  std::string JobState(const std::string& job) const;

  /// The last lines of each daemon's log (for failure messages).
  std::string LogTails() const;

  const std::filesystem::path& root() const { return root_; }

 private:
  pid_t StartDaemon(const std::string& name, const std::vector<std::string>& argv);
  void WaitForDaemon(const std::string& name, pid_t pid, const std::filesystem::path& ready,
                     double timeout_s);
  void WaitForIdleNode(double timeout_s);

  std::filesystem::path root_;
  std::vector<pid_t> daemons_;
  pid_t watchdog_ = 0;
  int watchdog_pipe_ = -1;
  bool stopped_ = false;
};

}  // namespace vfg::testing
