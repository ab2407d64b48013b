#pragma once
// `vfgrasp tags OBJECT`: what vfgrasp makes of an object (a mesh file or a one-link URDF):
// triangles, volume, mass, centre of mass, inertia about it, principal moments and axes, its
// whether its frame is principal at the COM, a URDF <inertial> for it, its planar regions and the
// tags `tags: auto` places on them (app/tags_placement.h); `--out layout.yaml` writes that
// layout.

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
  std::string auto_options;       ///< `--auto`: a YAML mapping of cam::AutoTagOptions' keys
  std::filesystem::path out;      ///< the tag layout file to write (empty: none)
  bool out_given = false;         ///< --out was given (an empty --out is refused)
  bool force = false;             ///< replace an existing --out file
};

/// Prints the object's report on stdout and writes --out. Returns 0; throws vfg::Error for an
/// unusable object, bad --auto options or --out path (checked first), or, with --out, an object
/// that no tag fits on.
int TagsCommand(const TagsOptions& options);

/// Registers `vfgrasp tags` (its arguments bound to a TagsOptions) on `app`.
void AddTagsCommand(CLI::App& app, CommandRun* chosen);

}  // namespace vfg::app
