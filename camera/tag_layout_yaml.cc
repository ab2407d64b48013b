#include "camera/tag_layout_yaml.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "core/error.h"

namespace vfg::cam {

namespace {

std::string Vec(const Eigen::Vector3d& v) {
  return fmt::format("[{}, {}, {}]", v.x(), v.y(), v.z());
}
std::string Pair(const Eigen::Vector2d& v) { return fmt::format("[{}, {}]", v.x(), v.y()); }

void WriteFace(std::ostream& out, const ObjectFace& f) {
  out << "  - name: " << f.name << "\n";
  out << "    origin: " << Vec(f.origin) << "\n";
  out << "    normal: " << Vec(f.normal) << "\n";
  out << "    u_axis: " << Vec(f.u_axis) << "\n";
  if (f.u_range) out << "    u_range: " << Pair(*f.u_range) << "\n";
  if (f.v_range) out << "    v_range: " << Pair(*f.v_range) << "\n";
  if (!f.polygon.empty()) {
    out << "    polygon:\n";
    for (const FaceVertex& p : f.polygon)
      out << fmt::format("      - {{u: {}, v: {}}}\n", p.u, p.v);
  }
}

}  // namespace

std::string TagLayoutYaml(const TagLayout& layout, const std::string& comment) {
  std::ostringstream out;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) out << "# " << line << "\n";
  out << "family: " << layout.family << "\n";
  out << "surface_offset_m: " << fmt::format("{}", layout.surface_offset_m) << "\n";
  out << "faces:\n";
  for (const ObjectFace& f : layout.faces) WriteFace(out, f);
  out << "tags:\n";
  for (const TagPlacement& t : layout.tags)
    out << fmt::format("  - {{id: {}, face: {}, size: {}, position: {}, rotation_deg: {}}}\n", t.id,
                       t.face, t.size_m, Pair(t.position), t.rotation_deg);
  return out.str();
}

void WriteTagLayoutYaml(const TagLayout& layout, const std::filesystem::path& file,
                        const std::string& comment) {
  std::ofstream out(file);
  out << TagLayoutYaml(layout, comment);
  out.close();
  if (!out) throw vfg::Error(fmt::format("{}: cannot write the tag layout", file.string()));
}

}  // namespace vfg::cam
