#pragma once
// camera.mp4: what the camera saw, with the detected tag outlines (green: used, orange: seen but
// rejected), the estimated object axes, an availability banner, the controller's mode and time.

#include <filesystem>
#include <memory>
#include <string>

#include "cosim/camera_rig.h"

namespace cv {
class VideoWriter;
}

namespace vfg::cosim {

class CameraVideo {
 public:
  /// Opens `file` for frames of the camera's size at its frame rate (MPEG-4 Part 2, "mp4v").
  /// Throws vfg::Error if OpenCV's video backend cannot write it.
  CameraVideo(const std::filesystem::path& file, const cam::CameraConfig& camera);
  ~CameraVideo();

  /// Appends `frame` with overlays; `mode` is the controller's current mode (e.g. "object").
  void Add(const CapturedFrame& frame, const std::string& mode);
  int frames() const { return frames_; }

 private:
  cam::CameraConfig camera_;
  std::unique_ptr<cv::VideoWriter> writer_;
  int frames_ = 0;
};

}  // namespace vfg::cosim
