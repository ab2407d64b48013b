#include "core/mtl_file.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <string>

#include "core/error.h"

namespace vfg {
namespace {

// `text` without leading and trailing white space.
std::string Trimmed(const std::string& text) {
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t\r\n") - first + 1);
}

}  // namespace

std::vector<MeshMaterial> ReadMtlFile(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw Error(fmt::format("{}: material library cannot be read", file.string()));
  std::vector<MeshMaterial> materials;
  std::string line;
  int line_no = 0;
  const auto fail = [&](const std::string& why) {
    throw Error(fmt::format("{}:{}: {}", file.string(), line_no, why));
  };
  const auto current = [&](const std::string& tag) -> MeshMaterial& {
    if (materials.empty()) fail(fmt::format("'{}' before the first 'newmtl'", tag));
    return materials.back();
  };
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream s(line);
    std::string tag;
    if (!(s >> tag) || tag[0] == '#') continue;
    if (tag == "newmtl") {
      std::string name;
      if (!(s >> name)) fail("'newmtl' needs a material name");
      materials.push_back(MeshMaterial{name, std::nullopt, {}});
    } else if (tag == "Kd") {
      Eigen::Vector3d rgb;
      std::string extra;
      if (!(s >> rgb.x() >> rgb.y() >> rgb.z()) || (s >> extra) || !rgb.allFinite() ||
          (rgb.array() < 0.0).any() || (rgb.array() > 1.0).any())
        fail("'Kd' needs three numbers in [0, 1] (r g b; the spectral and xyz forms are not read)");
      current(tag).diffuse_rgb = rgb;
    } else if (tag == "map_Kd") {
      std::string rest;
      std::getline(s, rest);
      const std::string name = Trimmed(rest);
      if (name.empty()) fail("'map_Kd' needs a texture file name");
      if (name[0] == '-')
        fail(fmt::format("'map_Kd {}': texture options (-s, -o, -clamp, ...) are not supported",
                         name));
      const std::filesystem::path texture = file.parent_path() / name;
      if (!std::filesystem::is_regular_file(texture))
        fail(fmt::format("map_Kd texture '{}' does not exist (looked for {})", name,
                         texture.string()));
      current(tag).diffuse_texture = std::filesystem::absolute(texture);
    }
  }
  return materials;
}

}  // namespace vfg
