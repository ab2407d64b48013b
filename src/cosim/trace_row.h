#pragma once
// One row of trace.csv: its column names and its values come from the same function
// (WriteTraceRow), so they cannot drift apart.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "control/controller.h"
#include "cosim/camera_rig.h"
#include "cosim/grasp_checks.h"
#include "sim/simulation.h"

namespace vfg::cosim {

/// One estimating camera of a rig in a trace row: its own newest measurement and how many of
/// its tags the newest fused measurement used.
struct CameraTraceSample {
  std::string name;
  const CameraMeasurement* latest = nullptr;
  int tags_used = 0;
};

/// What a trace row records at one time.
struct TraceSample {
  TimeUs t_us = 0;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  ///< true object pose
  Eigen::Vector3d x_d = Eigen::Vector3d::Zero();           ///< the scenario's goal
  Eigen::Matrix3d R_d = Eigen::Matrix3d::Identity();
  std::vector<sim::ContactState> contacts = std::vector<sim::ContactState>(3);
  control::ControlTorques torques;  ///< parts may be empty (norm 0)
  EnergyTerms energy;
  bool available = false;
  control::ControlMode mode = control::ControlMode::kGraspOnly;
  int availability_code = 0;
  const CameraMeasurement* latest = nullptr;  ///< newest released measurement, if any
  Eigen::Matrix3d R_vir = Eigen::Matrix3d::Identity();
  bool latched = false;  ///< the virtual targets have been latched (NaN columns until then)
  Eigen::Vector3d x_d_vir = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_d_vir = Eigen::Matrix3d::Identity();
  Eigen::Vector3d target_position = Eigen::Vector3d::Zero();
  /// Rigs of two or more estimating cameras: per camera (columns cam_<name>_...); else empty.
  std::vector<CameraTraceSample> cameras;
};

/// Receives a row's (name, value) pairs: names, values or both.
struct TraceRowSink {
  std::vector<std::string>* names = nullptr;
  std::vector<double>* values = nullptr;
  void Put(std::string_view name, double v);
  void Put(std::string_view prefix, std::string_view suffix, double v);  ///< prefix + suffix
  void Put(std::string_view prefix, int index, double v);                ///< prefix + index
};

void WriteTraceRow(const TraceSample& s, TraceRowSink* sink);

/// The column names (WriteTraceRow's names for a default sample with these cameras' columns:
/// none for one camera).
std::vector<std::string> TraceColumnNames(const std::vector<std::string>& cameras = {});

}  // namespace vfg::cosim
