#pragma once
// How a subcommand registers itself: each `*_command.h` declares `AddXCommand(parent, chosen)`
// beside its options struct, and the .cc defines it next to the command (app/cli.h).

#include <functional>

namespace CLI {
class App;
}  // namespace CLI

namespace vfg::app {

/// What the subcommand given on the command line runs once it is parsed: returns the exit code.
using CommandRun = std::function<int()>;

}  // namespace vfg::app
