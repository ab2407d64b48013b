#include "model/mesh.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <string>

#include "core/error.h"

namespace vfg::model {

Eigen::Vector3d TriangleMesh::TriangleNormal(int t) const {
  const auto& tri = triangles[t];
  const Eigen::Vector3d& a = vertices[tri[0]];
  return (vertices[tri[1]] - a).cross(vertices[tri[2]] - a).normalized();
}

TriangleMesh LoadObj(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw vfg::Error(fmt::format("{}: mesh file cannot be read", file.string()));
  TriangleMesh mesh;
  std::string line;
  int line_no = 0;
  const auto fail = [&](const std::string& why) {
    throw vfg::Error(fmt::format("{}:{}: {}", file.string(), line_no, why));
  };
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream s(line);
    std::string tag;
    if (!(s >> tag) || tag[0] == '#') continue;
    if (tag == "v") {
      Eigen::Vector3d v;
      if (!(s >> v.x() >> v.y() >> v.z())) fail("vertex needs three numbers");
      mesh.vertices.push_back(v);
    } else if (tag == "f") {
      std::vector<int> idx;
      std::string token;
      while (s >> token) {
        // "i", "i/t", "i//n", "i/t/n": only the position index matters; negatives are relative.
        int i = 0;
        try {
          i = std::stoi(token.substr(0, token.find('/')));
        } catch (const std::exception&) {
          fail(fmt::format("bad face index '{}'", token));
        }
        if (i < 0) i = static_cast<int>(mesh.vertices.size()) + i + 1;
        if (i < 1 || i > static_cast<int>(mesh.vertices.size()))
          fail(fmt::format("face index {} out of range", i));
        idx.push_back(i - 1);
      }
      if (idx.size() < 3) fail("face needs at least three vertices");
      for (std::size_t k = 1; k + 1 < idx.size(); ++k)
        mesh.triangles.push_back({idx[0], idx[k], idx[k + 1]});
    }
  }
  if (mesh.triangles.empty()) throw vfg::Error(fmt::format("{}: mesh has no faces", file.string()));
  return mesh;
}

}  // namespace vfg::model
