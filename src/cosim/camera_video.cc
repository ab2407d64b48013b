#include "cosim/camera_video.h"

#include <fmt/format.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "camera/opencv_camera.h"
#include "core/error.h"

namespace vfg::cosim {
namespace {

constexpr double kFrustumDepthM = 0.4;  // drawn length of an estimating camera's view pyramid

const cv::Scalar kWhite(255, 255, 255);

// Pixels of world points in a camera at X_WC (nullopt behind it).
std::vector<std::optional<cv::Point2d>> Project(const cam::CameraConfig& camera,
                                                const Eigen::Isometry3d& X_WC,
                                                const std::vector<Eigen::Vector3d>& p_W) {
  std::vector<std::optional<cv::Point2d>> out;
  for (const Eigen::Vector3d& p : p_W) {
    const Eigen::Vector3d q = X_WC.inverse() * p;
    if (q.z() < camera.clip.near_m) {
      out.emplace_back();
      continue;
    }
    std::vector<cv::Point2d> uv;
    cv::projectPoints(std::vector<cv::Point3d>{{q.x(), q.y(), q.z()}}, cv::Vec3d(0, 0, 0),
                      cv::Vec3d(0, 0, 0), cam::CameraMatrix(camera.intrinsics),
                      cam::DistortionVector(camera.distortion), uv);
    out.push_back(uv[0]);
  }
  return out;
}

void DrawFrustum(const cam::CameraConfig& viewer, const Eigen::Isometry3d& X_WV,
                 const CameraFrustum& f, cv::Mat* img) {
  const cam::Intrinsics& k = f.intrinsics;
  std::vector<Eigen::Vector3d> p_W = {f.X_WC.translation()};
  for (const auto& [u, v] : {std::pair{0.0, 0.0},
                             {1.0 * k.width, 0.0},
                             {1.0 * k.width, 1.0 * k.height},
                             {0.0, 1.0 * k.height}})
    p_W.push_back(f.X_WC *
                  (kFrustumDepthM * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0)));
  const std::vector<std::optional<cv::Point2d>> uv = Project(viewer, X_WV, p_W);
  const cv::Scalar colour(0, 220, 255);
  const auto line = [&](int a, int b) {
    if (uv[a] && uv[b]) cv::line(*img, *uv[a], *uv[b], colour, 2, cv::LINE_AA);
  };
  for (int c = 1; c <= 4; ++c) {
    line(0, c);
    line(c, c % 4 + 1);
  }
  if (uv[0])
    cv::putText(*img, f.name, *uv[0] + cv::Point2d(6, -6), cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 2,
                cv::LINE_AA);
}

// Tag outlines (used green, rejected orange) and the estimated object axes.
void DrawEstimate(const CapturedFrame& frame, const cam::CameraConfig& camera, cv::Mat* img) {
  const cam::ObjectPoseMeasurement* m = cam::Measurement(frame.result);
  for (const cam::TagDetection& d : frame.detections) {
    const bool used =
        m && std::find(m->tag_ids.begin(), m->tag_ids.end(), d.id) != m->tag_ids.end();
    const cv::Scalar colour = used ? cv::Scalar(60, 220, 60) : cv::Scalar(0, 140, 255);
    for (int c = 0; c < 4; ++c)
      cv::line(*img, d.corners[c], d.corners[(c + 1) % 4], colour, 2, cv::LINE_AA);
    cv::putText(*img, std::to_string(d.id), d.centre, cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 2,
                cv::LINE_AA);
  }
  if (!m) return;
  // Estimated object axes (0.1 m): x red, y green, z blue.
  std::vector<cv::Point3d> pts;
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.1, 0, 0),
                                   Eigen::Vector3d(0, 0.1, 0), Eigen::Vector3d(0, 0, 0.1)}) {
    const Eigen::Vector3d q = m->X_CO * p;
    pts.emplace_back(q.x(), q.y(), q.z());
  }
  std::vector<cv::Point2d> uv;
  cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                    cam::CameraMatrix(camera.intrinsics), cam::DistortionVector(camera.distortion),
                    uv);
  const cv::Scalar axes[3] = {{40, 40, 230}, {40, 200, 40}, {230, 90, 40}};
  for (int a = 0; a < 3; ++a)
    cv::arrowedLine(*img, uv[0], uv[a + 1], axes[a], 2, cv::LINE_AA, 0, 0.15);
}

}  // namespace

CameraVideo::CameraVideo(const std::filesystem::path& file, const std::vector<CameraSetup>& rig,
                         const std::vector<bool>& shown)
    : rig_(rig), tile_of_(rig.size(), -1), writer_(std::make_unique<cv::VideoWriter>()) {
  const CameraSetup* first = nullptr;
  int tiles = 0;
  for (std::size_t i = 0; i < rig.size(); ++i) {
    if (!shown[i]) continue;
    if (!first) first = &rig[i];
    tile_of_[i] = tiles++;
  }
  if (!first) throw vfg::Error(fmt::format("{}: no camera to show", file.string()));
  columns_ = std::min(tiles, 3);
  const int rows = (tiles + columns_ - 1) / columns_;
  const cam::Intrinsics& k = first->camera.intrinsics;
  tiles_.assign(static_cast<std::size_t>(tiles), cv::Mat::zeros(k.height, k.width, CV_8UC3));
  const cv::Size size(columns_ * k.width, rows * k.height);
  writer_->open(file.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'),
                first->camera.timing.fps, size);
  if (!writer_->isOpened())
    throw vfg::Error(fmt::format("{}: OpenCV cannot write an mp4v video here", file.string()));
}

CameraVideo::~CameraVideo() = default;

cv::Mat CameraVideo::Annotated(const CapturedFrame& frame, control::ControlMode mode,
                               const std::vector<CameraFrustum>& frusta) const {
  const CameraSetup& setup = rig_[static_cast<std::size_t>(frame.camera)];
  cv::Mat img = frame.image.rgb.clone();
  const bool record_only = setup.role == CameraRole::kRecord;
  if (!record_only) DrawEstimate(frame, setup.camera, &img);
  for (const CameraFrustum& f : frusta) DrawFrustum(setup.camera, frame.X_WC, f, &img);
  // Banner: this frame's vision result (or the camera's name), the controller's mode, the time.
  const cam::ObjectPoseMeasurement* m = cam::Measurement(frame.result);
  const int h = 44;
  const cv::Scalar colour = record_only ? cv::Scalar(90, 90, 90)
                            : m         ? cv::Scalar(40, 120, 40)
                                        : cv::Scalar(40, 40, 170);
  cv::rectangle(img, cv::Rect(0, 0, img.cols, h), colour, cv::FILLED);
  std::string status = record_only ? "OVERVIEW (record only)"
                       : m         ? fmt::format("AVAILABLE  tags {}", fmt::join(m->tag_ids, ","))
                                   : fmt::format("UNAVAILABLE  {}",
                                                 EnumName(std::get<cam::Unavailable>(frame.result).reason));
  if (tiles_.size() > 1) status = setup.name + ": " + status;
  cv::putText(img, status, cv::Point(8, 18), cv::FONT_HERSHEY_SIMPLEX, 0.55, kWhite, 1,
              cv::LINE_AA);
  cv::putText(img, fmt::format("control target: {}", EnumName(mode)), cv::Point(8, 38),
              cv::FONT_HERSHEY_SIMPLEX, 0.5, kWhite, 1, cv::LINE_AA);
  const std::string time = fmt::format("t = {:6.2f} s", UsToSeconds(frame.t_capture_us));
  cv::putText(img, time, cv::Point(img.cols - 150, 18), cv::FONT_HERSHEY_SIMPLEX, 0.55, kWhite, 1,
              cv::LINE_AA);
  return img;
}

void CameraVideo::Add(const CapturedFrame& frame, control::ControlMode mode,
                      const std::vector<CameraFrustum>& frusta) {
  const int tile = tile_of_[static_cast<std::size_t>(frame.camera)];
  if (tile < 0) return;
  cv::Mat img = Annotated(frame, mode, frusta);
  cv::Mat& slot = tiles_[static_cast<std::size_t>(tile)];
  if (img.size() != slot.size()) cv::resize(img, img, slot.size(), 0, 0, cv::INTER_AREA);
  slot = img;
  if (tile == 0) first_camera_updated_ = true;
}

void CameraVideo::Flush() {
  if (!first_camera_updated_) return;
  first_camera_updated_ = false;
  const cv::Mat& slot = tiles_.front();
  if (tiles_.size() == 1) {
    writer_->write(slot);
  } else {
    const int rows = (static_cast<int>(tiles_.size()) + columns_ - 1) / columns_;
    cv::Mat all = cv::Mat::zeros(rows * slot.rows, columns_ * slot.cols, CV_8UC3);
    for (std::size_t t = 0; t < tiles_.size(); ++t)
      tiles_[t].copyTo(
          all(cv::Rect(static_cast<int>(t) % columns_ * slot.cols,
                       static_cast<int>(t) / columns_ * slot.rows, slot.cols, slot.rows)));
    writer_->write(all);
  }
  ++frames_;
}

}  // namespace vfg::cosim
