#include "core/obj_file.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "core/error.h"

namespace vfg {
namespace {

// A 1-based (or negative, relative) OBJ index `text` of one of `count` items, 0-based; -1 for an
// empty text when `optional`. Throws through `fail`.
int ResolveIndex(const std::string& text, long count, bool optional, const char* what,
                 const std::function<void(const std::string&)>& fail) {
  if (text.empty() && optional) return -1;
  std::size_t used = 0;
  long value = 0;
  try {
    value = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || value == 0)
    fail(fmt::format("bad {} index '{}'", what, text));
  const long resolved = value > 0 ? value - 1 : count + value;
  if (resolved < 0 || resolved >= count)
    fail(fmt::format("face index {} refers to a {} not yet defined ({} so far)", value, what,
                     count));
  return static_cast<int>(resolved);
}

// One `f` record's corners: position and texture-coordinate indices, fanned into triangles.
void ReadFace(std::istringstream& s, int material, int line_no, ObjGeometry& obj,
              const std::function<void(const std::string&)>& fail) {
  std::vector<int> position, texcoord;
  std::string token;
  while (s >> token) {
    const std::size_t slash = token.find('/');
    position.push_back(ResolveIndex(token.substr(0, slash), static_cast<long>(obj.vertices.size()),
                                    false, "vertex", fail));
    const std::string rest = slash == std::string::npos ? "" : token.substr(slash + 1);
    texcoord.push_back(ResolveIndex(rest.substr(0, rest.find('/')),
                                    static_cast<long>(obj.texcoords.size()), true,
                                    "texture coordinate", fail));
  }
  if (position.size() < 3) fail("a face needs at least three corners");
  for (std::size_t k = 1; k + 1 < position.size(); ++k) {
    obj.triangles.push_back({position[0], position[k], position[k + 1]});
    obj.triangle_texcoords.push_back({texcoord[0], texcoord[k], texcoord[k + 1]});
    obj.triangle_materials.push_back(material);
    obj.triangle_lines.push_back(line_no);
  }
}

// The index of `name` in `names`, appended if new.
int MaterialIndex(std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it != names.end()) return static_cast<int>(it - names.begin());
  names.push_back(name);
  return static_cast<int>(names.size()) - 1;
}

}  // namespace

ObjGeometry ReadObjFile(const std::filesystem::path& file, std::size_t max_triangles) {
  std::ifstream in(file);
  if (!in) throw Error(fmt::format("{}: mesh file cannot be read", file.string()));
  ObjGeometry obj;
  std::string line;
  int line_no = 0, material = -1;
  const std::function<void(const std::string&)> fail = [&](const std::string& why) {
    throw Error(fmt::format("{}:{}: {}", file.string(), line_no, why));
  };
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream s(line);
    std::string tag;
    if (!(s >> tag) || tag[0] == '#') continue;
    if (tag == "v") {
      Eigen::Vector3d v;
      if (!(s >> v.x() >> v.y() >> v.z()) || !v.allFinite()) fail("'v' needs three finite numbers");
      obj.vertices.push_back(v);
    } else if (tag == "vt") {
      // "vt u [v [w]]": v defaults to 0, w is not used.
      Eigen::Vector2d uv(0.0, 0.0);
      if (!(s >> uv.x())) fail("'vt' needs one to three finite numbers");
      if (s >> uv.y(); s.fail() && !s.eof()) fail("'vt' needs one to three finite numbers");
      if (!uv.allFinite()) fail("'vt' needs one to three finite numbers");
      obj.texcoords.push_back(uv);
    } else if (tag == "f") {
      ReadFace(s, material, line_no, obj, fail);
      if (obj.triangles.size() > max_triangles)
        fail(fmt::format("more than {} triangles (the limit of a mesh file)", max_triangles));
    } else if (tag == "usemtl") {
      std::string name;
      if (!(s >> name)) fail("'usemtl' needs a material name");
      material = MaterialIndex(obj.material_names, name);
    } else if (tag == "mtllib") {
      std::string name;
      while (s >> name) obj.material_libraries.push_back(name);
    }
  }
  if (obj.triangles.empty()) throw Error(fmt::format("{}: mesh has no faces", file.string()));
  return obj;
}

}  // namespace vfg
