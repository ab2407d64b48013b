#pragma once
// What a camera sees at a time t: the one place that places the hand (from q), the object, the
// occluders (along their paths) and the camera (its mount, turned to the look-at path) into a
// renderable scene. The camera rig sees through it, and so does every view of an episode
// (camera_view.h: `vfgrasp render`, `vfgrasp bench render`, the Python module).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "camera/render/scene.h"
#include "cosim/camera_setup.h"
#include "cosim/scene_builder.h"
#include "model/kinematics.h"

namespace vfg::cosim {

/// A camera placed to see a scene: the builder of what it draws (hand, object, tags, look), the
/// camera's setup and the hand-arm body it rides on (-1: fixed in the world).
struct CameraViewpoint {
  const SceneBuilder& scenes;
  const CameraSetup& setup;
  int mount_body = -1;
};

/// The state seen at t_s: the hand at q, the object at X_WO, the occluders along their paths.
struct ViewedState {
  const Eigen::VectorXd& q;
  const Eigen::Isometry3d& X_WO;
  const std::vector<OccluderSpec>& occluders;
  double t_s = 0.0;
};

/// Builds `scene` for `state` as `camera` sees it (the hand's kinematics left in `kin`); returns
/// the camera pose X_WC at t_s.
Eigen::Isometry3d BuildCameraView(const CameraViewpoint& camera, const ViewedState& state,
                                  model::KinematicsData* kin, cam::Scene* scene);

}  // namespace vfg::cosim
