#pragma once
// A benchmark's result file (bench_sim.json, bench_render.json, bench_loop.json,
// bench_dataset.json, vision.json): its own figures, and the part every bench result shares,
// written here once.

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "run/output_dir.h"

namespace vfg::app {

/// Throws vfg::Error unless a benchmark's --out (if given) may be written as a `kind` result:
/// checked before the benchmark runs, not after.
void CheckBenchOut(const std::optional<std::filesystem::path>& out, const run::OutputKind& kind);

/// Writes the result folder `out` of a `kind` benchmark, staged: `kind.signature_file` holds
/// `figures` and the shared part — "benchmark": `benchmark` (unless empty: vision.json has
/// none), "machine" (MachineDescription()) and "vfgrasp_version" — as indented JSON; `also`, if
/// given, writes further files into the staging folder first. Returns the result folder.
std::filesystem::path WriteBenchResult(
    const std::filesystem::path& out, const run::OutputKind& kind, const std::string& benchmark,
    nlohmann::json figures, const std::function<void(const std::filesystem::path&)>& also = {});

}  // namespace vfg::app
