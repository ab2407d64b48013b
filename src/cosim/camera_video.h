#pragma once
// camera.mp4: what the cameras saw, one tile per camera of the rig (in rig order, at the first
// camera's size and frame rate; a tile shows its camera's newest frame). Estimating cameras show
// the detected tag outlines (green: used, orange: seen but rejected), the estimated object axes
// and a banner with their own vision result; a record-only camera's tile shows its name and, if
// it draws them, the estimating cameras' view frusta. Every banner has the controller's mode and
// the time.

#include <Eigen/Geometry>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "control/controller.h"
#include "cosim/camera_rig.h"

namespace cv {
class Mat;
class VideoWriter;
}  // namespace cv

namespace vfg::cosim {

/// An estimating camera's view as an overview camera draws it.
struct CameraFrustum {
  std::string name;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  cam::Intrinsics intrinsics;
};

class CameraVideo {
 public:
  /// Opens `file` for frames tiling the cameras of `rig` marked in `shown` (MPEG-4 Part 2,
  /// "mp4v"). Throws vfg::Error if OpenCV's video backend cannot write it.
  CameraVideo(const std::filesystem::path& file, const std::vector<CameraSetup>& rig,
              const std::vector<bool>& shown);
  ~CameraVideo();

  /// Takes camera `frame.camera`'s frame with overlays; `mode` is the controller's current mode
  /// (its banner names it: "object", ...), `frusta` what this camera draws.
  void Add(const CapturedFrame& frame, control::ControlMode mode,
           const std::vector<CameraFrustum>& frusta = {});
  /// Writes the video's next frame if the first camera gave a new one since the last call (the
  /// episode calls it once every camera has taken the frames due at a time, so that the tiles
  /// of cameras capturing at the same instant show the same instant).
  void Flush();
  int frames() const { return frames_; }

 private:
  cv::Mat Annotated(const CapturedFrame& frame, control::ControlMode mode,
                    const std::vector<CameraFrustum>& frusta) const;

  std::vector<CameraSetup> rig_;
  std::vector<int> tile_of_;  // camera index in the rig -> tile (-1: not shown)
  std::vector<cv::Mat> tiles_;
  std::unique_ptr<cv::VideoWriter> writer_;
  int columns_ = 1;
  int frames_ = 0;
  bool first_camera_updated_ = false;
};

}  // namespace vfg::cosim
