#pragma once
// An episode's current state as its cameras see it (camera_scene.h builds the scene): the view
// `vfgrasp bench render` draws, the images and tag visibility `vfgrasp render` and the Python
// module give. It sits above the episode; the camera rig, below the episode, sees through
// camera_scene.h alone.

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <vector>

#include "camera/render/renderer.h"
#include "camera/render/scene.h"
#include "camera/tag_visibility.h"

namespace vfg::cosim {

class Episode;

/// A scene and the pose of the camera that sees it.
struct CameraView {
  cam::Scene scene;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
};

/// The camera's view of an episode's current state (after Reset or any Step). Throws vfg::Error
/// if its scenario has no camera.
CameraView ViewOfEpisode(const Episode& episode, int camera = 0);

/// The episode's current state as `vfgrasp render` shows it: colour (with the camera's pixel
/// noise for the frame index of t), depth and instance mask, the poses, and every tag's
/// visibility (ground truth).
struct RenderedView {
  double t_s = 0.0;
  cam::RenderedFrame frame;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_CO = Eigen::Isometry3d::Identity();
  std::vector<cam::TagVisibility> tags;
};
/// Renders ViewOfEpisode with `renderer` (made for the scenario's camera).
RenderedView RenderEpisodeView(const Episode& episode, cam::Renderer& renderer, int camera = 0);

/// One tag's visibility as render.json lists it (id, faces_camera, area_px, in_frame_fraction,
/// visible_fraction, corners_px).
nlohmann::json TagVisibilityJson(const cam::TagVisibility& v);

}  // namespace vfg::cosim
