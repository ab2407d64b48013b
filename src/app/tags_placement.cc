#include "app/tags_placement.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <system_error>

#include "camera/tag_layout_yaml.h"
#include "core/config_node.h"
#include "core/error.h"
#include "core/field_json.h"
#include "core/files.h"

namespace vfg::app {

namespace fs = std::filesystem;

namespace {

std::string Vec(const Eigen::Vector3d& v, const char* format = "{:+.4f}") {
  return fmt::format("({}, {}, {})", fmt::format(fmt::runtime(format), v.x()),
                     fmt::format(fmt::runtime(format), v.y()),
                     fmt::format(fmt::runtime(format), v.z()));
}

// Each region: outward normal, plane offset from the origin, area and triangle count.
void PrintRegions(const std::vector<cam::PlanarRegion>& regions) {
  std::printf("planar regions: %zu (edge-connected coplanar triangles, largest first)\n",
              regions.size());
  for (std::size_t i = 0; i < regions.size(); ++i)
    std::printf("  %2zu  normal %s  plane %s m from the origin  area %.6g m^2  (%zu triangles)\n",
                i + 1, Vec(regions[i].normal).c_str(),
                fmt::format("{:.6g}", regions[i].offset).c_str(), regions[i].area,
                regions[i].triangles.size());
}

// Each face that got tags: its rectangle and where the tags sit on it.
void PrintLayout(const cam::TagLayout& layout) {
  for (const cam::ObjectFace& f : layout.faces) {
    std::printf("  %s: normal %s, centre %s m, rectangle %.4g x %.4g m\n", f.name.c_str(),
                Vec(f.normal).c_str(), Vec(f.origin, "{:.6g}").c_str(),
                (*f.u_range)[1] - (*f.u_range)[0], (*f.v_range)[1] - (*f.v_range)[0]);
    for (const cam::TagPlacement& t : layout.tags)
      if (t.face == f.name)
        std::printf("    tag %d: edge %.6g m at (u, v) = (%.6g, %.6g) m\n", t.id, t.size_m,
                    t.position.x(), t.position.y());
  }
}

// The options as `--auto` (and `tags: {auto: ...}`) take them, those without a value left out.
std::string OptionsText(const cam::AutoTagOptions& options) {
  nlohmann::json j = FieldsToJson(options);
  for (auto it = j.begin(); it != j.end();) it = it->is_null() ? j.erase(it) : std::next(it);
  return j.dump();
}

}  // namespace

cam::AutoTagOptions ReadAutoTagOptions(const std::string& mapping) {
  cam::AutoTagOptions options;
  if (mapping.empty()) return options;
  const ConfigNode node = ConfigNode::LoadString(mapping, "--auto");
  ReadFields(node, options);
  return options;
}

void CheckLayoutOut(const fs::path& out, bool force) {
  if (out.empty()) throw Error("--out is empty: give the path of the layout file to write");
  const std::string given = fmt::format("--out '{}'", out.string());
  std::error_code ec;
  const fs::file_status status = fs::status(out, ec);
  if (fs::is_directory(status) || !out.has_filename())
    throw Error(given + " is a folder: give the path of the layout file to write");
  if (fs::is_symlink(fs::symlink_status(out, ec)) && !fs::exists(status))
    throw Error(given + " is a symbolic link that leads nowhere");
  if (fs::exists(status) && !fs::is_regular_file(status))
    throw Error(given + " exists and is not a regular file");
  if (fs::exists(status) && !force)
    throw Error(given +
                " is an existing file: vfgrasp does not overwrite it (--force replaces it)");
  const fs::path folder = fs::absolute(out).parent_path();
  if (!fs::is_directory(folder))
    throw Error(fmt::format("{}: the folder '{}' does not exist", given, folder.string()));
  if (::access(folder.c_str(), W_OK) != 0)
    throw Error(fmt::format("{}: the folder '{}' cannot be written: {}", given, folder.string(),
                            std::strerror(errno)));
}

std::optional<cam::TagLayout> PrintPlacement(const cosim::ObjectSurface& surface,
                                             const cam::AutoTagOptions& options,
                                             const std::string& object, bool required) {
  PrintRegions(surface.regions);
  try {
    const cam::TagLayout layout = cam::PlaceTags(surface.regions, options);
    std::printf("tags placed (tags: {auto: %s}): %zu on %zu faces\n", OptionsText(options).c_str(),
                layout.tags.size(), layout.faces.size());
    PrintLayout(layout);
    return layout;
  } catch (const Error& e) {
    if (required) throw Error(fmt::format("{}: {}", object, e.what()));
    std::printf("no tags placed: %s\n", e.what());
    return std::nullopt;
  }
}

void WriteLayout(const cam::TagLayout& layout, const fs::path& out, const std::string& command) {
  const std::string comment = fmt::format(
      "Written by `{}`.\nIn the mesh file's frame [m]; edit by hand and give it to a scenario "
      "as camera.tags: FILE.",
      command);
  WriteFileAtomically(out, cam::TagLayoutYaml(layout, comment));
  std::printf("tag layout written: %s\n", out.string().c_str());
}

}  // namespace vfg::app
