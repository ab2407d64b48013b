#include "core/obj_file.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.h"

namespace vfg {

ObjGeometry ReadObjFile(const std::filesystem::path& file, std::size_t max_triangles) {
  std::ifstream in(file);
  if (!in) throw Error(fmt::format("{}: mesh file cannot be read", file.string()));
  ObjGeometry obj;
  std::string line;
  int line_no = 0;
  const auto fail = [&](const std::string& why) {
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
    } else if (tag == "f") {
      std::vector<int> idx;
      std::string token;
      while (s >> token) {
        // The position index only; the whole number must parse and must not be 0.
        const std::string number = token.substr(0, token.find('/'));
        std::size_t used = 0;
        long value = 0;
        try {
          value = std::stol(number, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != number.size() || value == 0)
          fail(fmt::format("bad face index '{}'", token));
        const long count = static_cast<long>(obj.vertices.size());
        const long resolved = value > 0 ? value - 1 : count + value;
        if (resolved < 0 || resolved >= count)
          fail(fmt::format("face index {} refers to a vertex not yet defined ({} so far)", value,
                           count));
        idx.push_back(static_cast<int>(resolved));
      }
      if (idx.size() < 3) fail("a face needs at least three corners");
      for (std::size_t k = 1; k + 1 < idx.size(); ++k)
        obj.triangles.push_back({idx[0], idx[k], idx[k + 1]});
      if (obj.triangles.size() > max_triangles)
        fail(fmt::format("more than {} triangles (the limit of a mesh file)", max_triangles));
    } else if (tag == "mtllib") {
      std::string name;
      while (s >> name) obj.material_libraries.push_back(name);
    }
  }
  if (obj.triangles.empty()) throw Error(fmt::format("{}: mesh has no faces", file.string()));
  return obj;
}

}  // namespace vfg
