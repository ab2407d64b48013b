#pragma once
// `vfgrasp render SCENARIO.yaml --at T [--out DIR]`: the scene as the camera sees it at time T.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/command.h"

namespace vfg::app {

struct RenderOptions {
  std::filesystem::path scenario;
  double at_s = 0.0;
  std::optional<std::filesystem::path> out;  ///< default results/<scenario name>/render_<T>s/
  std::vector<std::string> overrides;
  bool quiet = false;
  bool force = false;  ///< replace an --out folder that is not a previous result of this command
};

/// Simulates the scenario up to T (true object pose in the controller), renders the camera's
/// view and writes rgb.png, depth.png (false colour), mask.png (false colour), mask_ids.png
/// (16-bit ids) and render.json (poses, tag visibility). Returns the exit code.
int RenderCommand(const RenderOptions& options);

/// Registers `vfgrasp render` (its arguments bound to a RenderOptions) on `app`.
void AddRenderCommand(CLI::App& app, CommandRun* chosen);

}  // namespace vfg::app
