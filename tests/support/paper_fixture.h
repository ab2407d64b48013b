#pragma once
// Shared test fixtures: the paper's models, Table 3 posture and file helpers.

#include <unistd.h>

#include <Eigen/Core>
#include <filesystem>
#include <fstream>
#include <string>

#include "model/hand_arm_model.h"
#include "model/object_model.h"
#include "support/temp_dirs.h"

namespace vfg::testing {

inline std::filesystem::path SourceRoot() { return VFGRASP_SOURCE_ROOT; }
inline std::filesystem::path Asset(const std::string& name) {
  return SourceRoot() / "assets" / name;
}

inline const std::vector<std::string>& JointOrder() {
  static const std::vector<std::string> order = {"a1",  "a2",  "a3",  "a4",  "a5",  "j11",
                                                 "j12", "j13", "j14", "j15", "j21", "j22",
                                                 "j23", "j24", "j31", "j32", "j33", "j34"};
  return order;
}

inline model::HandArmModel PaperHand() {
  return model::LoadHandArmUrdf(Asset("hand_arm.urdf"), JointOrder(),
                                {"thumb_tip", "finger2_tip", "finger3_tip"});
}

inline model::RigidObjectModel PaperPrism() { return model::LoadObjectUrdf(Asset("prism.urdf")); }

/// Table 3 joint angles.
inline Eigen::VectorXd Table3Q() {
  Eigen::VectorXd q(18);
  q << -0.183, -1.369, 1.898, 1.343, -0.787, 1.007, 0.235, -0.771, 1.338, 0.328, 0.242, -0.733,
      1.122, 0.754, 2.019, -0.924, 0.912, 1.088;
  return q;
}

/// Table 3 object position.
inline Eigen::Vector3d Table3X() { return Eigen::Vector3d(0.158, 0.501, 0.681); }

/// A fresh empty folder under the system temp dir, private to this process (ctest runs test cases
/// of one fixture in processes of their own, two at a time: a shared name raced). Removed when the
/// test passes, kept (and named on stdout) when it fails.
inline std::filesystem::path FreshDir(const std::string& name) {
  const std::filesystem::path dir =
      TempPath("vfgrasp_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Writes `text` to `file` and returns the path.
inline std::filesystem::path WriteFile(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file) << text;
  return file;
}

/// Contents of a file.
inline std::string ReadFile(const std::filesystem::path& file) {
  std::ifstream in(file);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace vfg::testing
