// vfgrasp: the command-line front end. Each subcommand registers itself beside its options
// struct (app/*_command.h); this file only builds the command tree and dispatches to the one
// given. Exit codes: 0 ok, 1 run failed, 2 bad input.

#include <malloc.h>
#include <signal.h>

#include <CLI/CLI.hpp>

#include "app/bench_command.h"
#include "app/cli.h"
#include "app/dataset_command.h"
#include "app/render_command.h"
#include "app/run_command.h"
#include "app/status_command.h"
#include "app/sweep_command.h"
#include "app/tags_command.h"
#include "run/output_dir.h"
#include "run/version.h"

int main(int argc, char** argv) {
  // Keep freed heap memory mapped: otherwise glibc returns the renderer's buffers to the kernel
  // and the tag detector's allocations page-fault again after every render (measured 3.5 ms
  // instead of 1.0 ms per detection).
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  // Ctrl-C, kill and a closed terminal remove the staging folders; a file size limit (ulimit -f)
  // makes a write fail (EFBIG, reported with the file) instead of killing the process.
  vfg::run::RemoveStagingOnStopSignals();
  ::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{
      "vfgrasp: vision-in-the-loop grasping and manipulation simulator\n"
      "(Kawamura, Tahara, Kurazume, Hasegawa: robust grasping against lack of real-time "
      "object information)"};
  app.set_version_flag("--version", vfg::run::VersionString());
  app.require_subcommand(1);
  // The subcommands, in the order --help lists them; the one given sets `chosen`.
  vfg::app::CommandRun chosen;
  vfg::app::AddRunCommand(app, &chosen);
  vfg::app::AddRenderCommand(app, &chosen);
  vfg::app::AddSweepCommand(app, &chosen);
  vfg::app::AddDatasetCommand(app, &chosen);
  vfg::app::AddMergeCommand(app, &chosen);
  vfg::app::AddStatusCommand(app, &chosen);
  vfg::app::AddTagsCommand(app, &chosen);
  vfg::app::AddBenchCommands(app, &chosen);
  return vfg::app::ParseAndRun(app, chosen, argc, argv);
}
