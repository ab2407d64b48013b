#include "model/urdf_util.h"

#include <console_bridge/console.h>
#include <fmt/format.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <mutex>
#include <string>
#include <vector>

#include "core/config_node.h"
#include "core/error.h"

namespace vfg::model {

namespace {

// Collects urdfdom's console messages (it prints its parse errors through console_bridge) so
// that they become part of vfgrasp's error instead of lines on stderr before it.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN && messages.size() < 3)
      messages.push_back(text);
  }
  std::vector<std::string> messages;
};

std::mutex& ConsoleMutex() {
  static std::mutex m;
  return m;
}

}  // namespace

urdf::ModelInterfaceSharedPtr ParseUrdfFile(const std::filesystem::path& file) {
  if (const std::string problem = vfg::RegularFileProblem(file); !problem.empty())
    throw vfg::Error(fmt::format("{}: URDF {}", file.string(), problem));
  CollectingHandler handler;
  urdf::ModelInterfaceSharedPtr model;
  {
    const std::lock_guard<std::mutex> lock(ConsoleMutex());
    console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
    console_bridge::useOutputHandler(&handler);
    model = urdf::parseURDFFile(file.string());
    console_bridge::useOutputHandler(previous);
  }
  if (!model) {
    std::string why;
    for (const std::string& m : handler.messages)
      why += fmt::format("{}{}", why.empty() ? "" : "; ", m);
    throw vfg::Error(fmt::format("{}: not a valid URDF (urdfdom: {})", file.string(),
                                 why.empty() ? "could not parse it" : why));
  }
  return model;
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

MassProperties ReadDiagonalInertial(const urdf::Link& link, const std::string& file) {
  const urdf::Inertial& in = *link.inertial;
  const Eigen::Isometry3d X = ToIsometry(in.origin);
  if ((X.linear() - Eigen::Matrix3d::Identity()).norm() > 1e-9)
    throw vfg::Error(
        fmt::format("{}: link '{}': inertial origin must have rpy = 0 (the inertia "
                    "axes must be the link axes)",
                    file, link.name));
  if (std::abs(in.ixy) > 1e-12 || std::abs(in.ixz) > 1e-12 || std::abs(in.iyz) > 1e-12)
    throw vfg::Error(
        fmt::format("{}: link '{}': inertia must be diagonal in the link frame", file, link.name));
  if (in.ixx <= 0.0 || in.iyy <= 0.0 || in.izz <= 0.0)
    throw vfg::Error(
        fmt::format("{}: link '{}': inertia diagonal must be positive", file, link.name));
  return MassProperties{in.mass, X.translation(), Eigen::Vector3d(in.ixx, in.iyy, in.izz)};
}

FullMassProperties ReadInertial(const urdf::Link& link, const std::string& file) {
  const urdf::Inertial& in = *link.inertial;
  const auto fail = [&](const std::string& why) {
    throw vfg::Error(fmt::format("{}: link '{}': {}", file, link.name, why));
  };
  if (!(in.mass > 0.0) || !std::isfinite(in.mass)) fail("the inertial needs a positive mass");
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!I.allFinite()) fail("the inertia has a value that is not a finite number");
  const Eigen::Isometry3d X = ToIsometry(in.origin);
  const Eigen::Vector3d m = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
  if (m.minCoeff() <= 0.0)
    fail(
        fmt::format("the inertia's principal moments ({:.6g}, {:.6g}, {:.6g}) kg m^2 must be "
                    "positive",
                    m.x(), m.y(), m.z()));
  if (m.z() > (m.x() + m.y()) * (1.0 + 1e-9))
    fail(
        fmt::format("the inertia is no body's: its largest principal moment {:.6g} kg m^2 "
                    "exceeds the sum of the other two ({:.6g})",
                    m.z(), m.x() + m.y()));
  // Identity rpy keeps the entries as written (no rounding for the usual case).
  const bool turned = X.linear() != Eigen::Matrix3d::Identity();
  return FullMassProperties{in.mass, X.translation(),
                            turned ? Eigen::Matrix3d(X.linear() * I * X.linear().transpose()) : I};
}

VisualGeometry ReadVisual(const urdf::Visual& visual, const std::filesystem::path& dir,
                          const Eigen::Isometry3d& X_BL, const std::string& file,
                          const std::string& link) {
  VisualGeometry g;
  g.X_BG = X_BL * ToIsometry(visual.origin);
  if (visual.material) {
    const urdf::Color& c = visual.material->color;
    g.rgba = Eigen::Vector4d(c.r, c.g, c.b, c.a);
  }
  switch (visual.geometry->type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(*visual.geometry);
      g.kind = VisualGeometry::Kind::kBox;
      g.size = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
      break;
    }
    case urdf::Geometry::SPHERE:
      g.kind = VisualGeometry::Kind::kSphere;
      g.size = Eigen::Vector3d(static_cast<const urdf::Sphere&>(*visual.geometry).radius, 0, 0);
      break;
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(*visual.geometry);
      g.kind = VisualGeometry::Kind::kCylinder;
      g.size = Eigen::Vector3d(c.radius, c.length, 0);
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(*visual.geometry);
      g.kind = VisualGeometry::Kind::kMesh;
      g.mesh_file = dir / m.filename;
      g.mesh_scale = Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z);
      if (!std::filesystem::exists(g.mesh_file))
        throw vfg::Error(fmt::format("{}: link '{}': mesh '{}' does not exist", file, link,
                                     g.mesh_file.string()));
      break;
    }
  }
  return g;
}

}  // namespace vfg::model
