#include "cosim/camera_view.h"

#include <fmt/format.h>

#include "camera/image_noise.h"
#include "core/error.h"
#include "cosim/camera_scene.h"
#include "cosim/episode.h"

namespace vfg::cosim {

CameraView ViewOfEpisode(const Episode& episode, int camera) {
  const Scenario& sc = episode.scenario();
  if (camera < 0 || camera >= static_cast<int>(sc.cameras.size()))
    throw vfg::Error(fmt::format("{}: the scenario has no camera {}", sc.file.string(), camera));
  const CameraSetup& setup = sc.cameras[static_cast<std::size_t>(camera)];
  const SceneBuilder scenes(episode.hand(), episode.object(), setup.tags, sc.look);
  model::KinematicsData kin(episode.hand());
  CameraView view;
  view.X_WC = BuildCameraView({scenes, setup, episode.camera_mount_body(camera)},
                              {episode.simulation().q(), episode.simulation().object().X_WO,
                               sc.occluders, episode.time_s()},
                              &kin, &view.scene);
  return view;
}

RenderedView RenderEpisodeView(const Episode& episode, cam::Renderer& renderer, int camera_index) {
  const CameraView view = ViewOfEpisode(episode, camera_index);
  const CameraSetup& camera = episode.scenario().cameras[static_cast<std::size_t>(camera_index)];
  RenderedView r;
  r.t_s = episode.time_s();
  r.X_WC = view.X_WC;
  r.X_WO = episode.simulation().object().X_WO;
  r.X_CO = r.X_WC.inverse() * r.X_WO;
  renderer.Render(view.scene, r.X_WC, cam::RenderOutputs::kRgbDepthMask, &r.frame);
  const auto frame_index = static_cast<std::int64_t>(r.t_s * camera.camera.timing.fps);
  cam::AddCameraNoise(camera.camera.realism, frame_index, r.frame.region,
                      camera.camera.intrinsics.width, &r.frame.rgb);
  r.tags = cam::ComputeTagVisibility(camera.camera, camera.tags, r.X_CO, r.frame.mask,
                                     instance::kObject);
  return r;
}

nlohmann::json TagVisibilityJson(const cam::TagVisibility& v) {
  nlohmann::json corners = nlohmann::json::array();
  for (const Eigen::Vector2d& c : v.corners_px) corners.push_back({c.x(), c.y()});
  return {{"id", v.id},
          {"faces_camera", v.faces_camera},
          {"area_px", v.area_px},
          {"in_frame_fraction", v.in_frame_fraction},
          {"visible_fraction", v.visible_fraction},
          {"corners_px", corners}};
}

}  // namespace vfg::cosim
