#pragma once
// What the camera sees at a time t: the one place that places the hand (from q), the object,
// the occluders (along their paths) and the camera (its mount, turned to the look-at path) into a
// renderable scene. The camera rig, `vfgrasp render`, `vfgrasp bench render` and the datasets
// all see through it.

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <vector>

#include "camera/render/renderer.h"
#include "camera/render/scene.h"
#include "camera/tag_visibility.h"
#include "cosim/camera_setup.h"
#include "cosim/scene_builder.h"
#include "model/kinematics.h"

namespace vfg::cosim {

class Episode;

/// Builds `scene` for the hand at q (its kinematics left in `kin`), the object at X_WO and the
/// occluders at t_s; returns the camera pose X_WC at t_s.
Eigen::Isometry3d BuildCameraView(const SceneBuilder& scenes, const CameraSetup& setup,
                                  int mount_body, const std::vector<OccluderSpec>& occluders,
                                  const Eigen::VectorXd& q, const Eigen::Isometry3d& X_WO,
                                  double t_s, model::KinematicsData* kin, cam::Scene* scene);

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
