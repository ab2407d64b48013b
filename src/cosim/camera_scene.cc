#include "cosim/camera_scene.h"

namespace vfg::cosim {

Eigen::Isometry3d BuildCameraView(const CameraViewpoint& camera, const ViewedState& state,
                                  model::KinematicsData* kin, cam::Scene* scene) {
  model::ComputeKinematics(camera.scenes.hand(), state.q, kin);
  camera.scenes.Build(*kin, state.X_WO, OccludersAt(state.occluders, state.t_s), scene);
  return CameraPoseAt(camera.setup, camera.mount_body, *kin, state.t_s);
}

}  // namespace vfg::cosim
