#pragma once
// Runs a program found on PATH and collects what it printed (for Slurm's client commands).

#include <string>
#include <vector>

namespace vfg::app {

struct ProcessResult {
  bool started = false;  ///< false: the program could not be run (not on PATH)
  int exit_code = -1;    ///< -1 when it died of a signal
  std::string out, err;
};

/// Runs argv[0] (looked up on PATH) with `argv`, waits, and returns its exit code and output.
ProcessResult RunProcess(const std::vector<std::string>& argv);

}  // namespace vfg::app
