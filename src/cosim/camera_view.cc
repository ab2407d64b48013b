#include "cosim/camera_view.h"

#include "core/error.h"
#include "cosim/episode.h"

namespace vfg::cosim {

Eigen::Isometry3d BuildCameraView(const SceneBuilder& scenes, const CameraSetup& setup,
                                  int mount_body, const std::vector<OccluderSpec>& occluders,
                                  const Eigen::VectorXd& q, const Eigen::Isometry3d& X_WO,
                                  double t_s, model::KinematicsData* kin, cam::Scene* scene) {
  model::ComputeKinematics(scenes.hand(), q, kin);
  scenes.Build(*kin, X_WO, OccludersAt(occluders, t_s), scene);
  return CameraPoseAt(setup, mount_body, *kin, t_s);
}

CameraView ViewOfEpisode(const Episode& episode) {
  const Scenario& sc = episode.scenario();
  if (!sc.camera) throw vfg::Error(sc.file.string() + ": the scenario has no camera");
  const SceneBuilder scenes(episode.hand(), episode.object(), sc.camera->tags, sc.look);
  model::KinematicsData kin(episode.hand());
  CameraView view;
  view.X_WC = BuildCameraView(scenes, *sc.camera, episode.camera_mount_body(), sc.occluders,
                              episode.simulation().q(), episode.simulation().object().X_WO,
                              episode.time_s(), &kin, &view.scene);
  return view;
}

}  // namespace vfg::cosim
