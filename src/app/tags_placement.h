#pragma once
// The tag side of `vfgrasp tags OBJECT`: the mesh's planar regions, the tags `tags: auto` would
// place on them (the options of `--auto`, the keys of a scenario's `tags: {auto: {...}}`), and
// `--out layout.yaml`, that layout as a file a scenario's `camera.tags: FILE` takes unchanged
// (in the mesh file's frame, in metres).

#include <filesystem>
#include <optional>
#include <string>

#include "camera/tag_placement.h"
#include "cosim/object_tags.h"

namespace vfg::app {

/// `--auto MAPPING` read as a scenario's `tags: {auto: MAPPING}` (empty: every default); throws
/// vfg::ConfigError naming `--auto` and the key.
cam::AutoTagOptions ReadAutoTagOptions(const std::string& mapping);

/// Throws vfg::Error unless `out` may become the layout file: a new file in an existing,
/// writable folder, or (with `force`) an existing regular file to replace. Never a folder.
void CheckLayoutOut(const std::filesystem::path& out, bool force);

/// Prints the surface's planar regions and the tags placed on them. Returns the layout; when no
/// region holds a tag, prints why and, if `required` (--out), throws vfg::Error "OBJECT: why".
std::optional<cam::TagLayout> PrintPlacement(const cosim::ObjectSurface& surface,
                                             const cam::AutoTagOptions& options,
                                             const std::string& object, bool required);

/// Writes `layout` to `out` (whole or not at all), headed by the command that made it.
void WriteLayout(const cam::TagLayout& layout, const std::filesystem::path& out,
                 const std::string& command);

}  // namespace vfg::app
