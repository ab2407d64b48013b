#pragma once
// `vfgrasp tags OBJECT`: what vfgrasp makes of an object (a mesh file or a one-link URDF):
// triangles, volume, mass, centre of mass, inertia about it, principal moments and axes, its
// planar faces, whether its frame is principal at the COM, and a URDF <inertial> for it. The
// tag layout it will write (`--out layout.yaml`) comes with tag auto-placement.

#include <filesystem>
#include <optional>
#include <string>

#include "app/command.h"

namespace vfg::app {

struct TagsOptions {
  std::filesystem::path object;   ///< a mesh file (any format core/mesh_import.h reads) or a URDF
  std::optional<double> density;  ///< [kg/m^3]; default model::kDefaultDensity
  std::optional<double> mass;     ///< [kg]; instead of a density
  std::string units = "m";        ///< of a mesh file's coordinates (a URDF's mesh: its scale)
};

/// Prints the object's report on stdout. Returns 0; throws vfg::Error for an unusable object.
int TagsCommand(const TagsOptions& options);

/// Registers `vfgrasp tags` (its arguments bound to a TagsOptions) on `app`.
void AddTagsCommand(CLI::App& app, CommandRun* chosen);

}  // namespace vfg::app
