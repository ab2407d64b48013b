#pragma once
// `vfgrasp status DIR`: what a sweep or dataset folder holds — episodes done, failed (a sweep
// episode that ended in "error") and missing — and, for a folder submitted with --slurm, its
// jobs still queued or running and which array tasks a resubmission would run.

#include <filesystem>

#include "app/command.h"

namespace vfg::app {

struct StatusOptions {
  std::filesystem::path dir;
};

/// Prints the folder's state. Returns 0 when every episode is done, 1 otherwise.
int StatusCommand(const StatusOptions& options);

/// Registers `vfgrasp status` (its argument bound to a StatusOptions) on `app`.
void AddStatusCommand(CLI::App& app, CommandRun* chosen);

}  // namespace vfg::app
