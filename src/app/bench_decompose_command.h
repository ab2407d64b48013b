#pragma once
// `vfgrasp bench decompose [OBJECT] [--repeat N] [--out DIR]`: the time of a non-convex mesh's
// convex decomposition (HACD), and of reading it back from the decomposition cache.

#include <filesystem>
#include <optional>
#include <string>

#include "app/command.h"
#include "run/plot.h"

namespace vfg::app {

struct BenchDecomposeOptions {
  /// A one-link URDF or a mesh file (in `units`); the shipped L-bracket's STL by default.
  std::filesystem::path object =
      run::SourceRoot() / "assets" / "objects" / "l_bracket" / "l_bracket.stl";
  std::string units = "mm";  ///< of a mesh file's coordinates (a URDF's mesh: its scale)
  int repeat = 5;
  std::optional<std::filesystem::path> out;  ///< writes bench_decompose.json there
};

/// Decomposes the object's mesh `repeat` times (no cache) and reads it back from a private
/// cache folder as often; prints the pieces, hull / mesh volume and both medians.
int BenchDecomposeCommand(const BenchDecomposeOptions& options);

/// Registers `bench decompose` under `bench`.
void AddBenchDecomposeCommand(CLI::App& bench, CommandRun* chosen);

}  // namespace vfg::app
