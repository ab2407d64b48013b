#pragma once
// The command line's shared pieces (CLI11): registering a subcommand from its options struct,
// the validators of paths and durations, the Slurm options, and the parse-and-run of `main`.

#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "app/command.h"
#include "app/slurm_submit.h"
#include "core/enum_names.h"

namespace vfg::app {

/// Adds subcommand `name` to `parent`: one `Options` struct holds its values (the struct's
/// defaults are the defaults `--help` shows), `bind(cmd, options)` declares its arguments bound
/// to the struct's members, and when the subcommand is given `*chosen` becomes `run(options)`.
template <class Options>
CLI::App* AddCommand(CLI::App& parent, const std::string& name, const std::string& description,
                     void (*bind)(CLI::App*, Options*), int (*run)(const Options&),
                     CommandRun* chosen) {
  CLI::App* cmd = parent.add_subcommand(name, description);
  auto options = std::make_shared<Options>();
  bind(cmd, options.get());
  cmd->callback([options, run, chosen] { *chosen = [options, run] { return run(*options); }; });
  return cmd;
}

/// An option naming a value of enum `E` by its name in the enum's table (core/enum_names.h),
/// stored in `*member`; `--help` lists the names as CLI11 lists a set ({a,b}, sorted).
template <class E>
CLI::Option* AddEnumOption(CLI::App* cmd, const std::string& name, std::optional<E>* member,
                           const std::string& description) {
  std::set<std::string> names;
  for (const EnumEntry<E>& e : NamesOf(E{})) names.insert(e.name);
  return cmd
      ->add_option_function<std::string>(
          name, [member](const std::string& text) { *member = ParseEnum<E>(text); }, description)
      ->check(CLI::IsMember(names));
}

/// An existing file (FILE) or folder (DIR); the message says why a path is not one.
const CLI::Validator& ExistingFile();
const CLI::Validator& ExistingFolder();

/// A finite number > 0 (an option's physical quantity: a density, a mass).
CLI::Validator PositiveFinite();
/// A mesh file's length unit (core/mesh_import.h: LengthUnitScale's names).
CLI::Validator LengthUnit();
/// A benchmark's --duration: a finite number of simulated seconds > 0, at most a day.
CLI::Validator BenchSeconds();

/// --slurm and the options of its submission, shared by `sweep` and `dataset`.
void AddSlurmOptions(CLI::App* cmd, SlurmOptions* slurm);

/// Parses the command line and runs the chosen subcommand; returns the exit code (0 ok, 1 run
/// failed, 2 bad input, with the message on stderr).
int ParseAndRun(CLI::App& app, const CommandRun& chosen, int argc, char** argv);

}  // namespace vfg::app
