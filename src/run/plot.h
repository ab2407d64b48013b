#pragma once
// Plots are drawn by the matplotlib scripts in experiments/plots/ (run with /usr/bin/python3).

#include <filesystem>
#include <string>
#include <vector>

namespace vfg::run {

/// Runs experiments/plots/<script> with `args`. Returns "" on success, else what went wrong
/// (a plot failure never invalidates a run; the caller reports it).
std::string RunPlotScript(const std::string& script, const std::vector<std::string>& args);

/// Root of the source tree (assets/, experiments/), compiled in at configure time.
std::filesystem::path SourceRoot();

}  // namespace vfg::run
