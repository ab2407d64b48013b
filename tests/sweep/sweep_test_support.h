#pragma once
// A small sweep over fig4.yaml for the tests: short episodes, few of them.

#include <filesystem>
#include <string>

#include "support/paper_fixture.h"

namespace vfg::testing {

/// Writes a sweep file into `dir` whose base is the shipped fig4.yaml; `blocks` is the YAML of
/// the blocks list.
inline std::filesystem::path WriteSweep(const std::filesystem::path& dir, const std::string& blocks,
                                        double duration_s = 1.0) {
  return WriteFile(dir / "sweep.yaml",
                   "name: test_sweep\n"
                   "base: " +
                       (SourceRoot() / "experiments" / "fig4.yaml").string() +
                       "\n"
                       "fixed: {duration_s: " +
                       std::to_string(duration_s) +
                       ", occluders: []}\n"
                       "smoke: {episodes: 2, duration_s: 0.5}\n"
                       "blocks:\n" +
                       blocks);
}

}  // namespace vfg::testing
