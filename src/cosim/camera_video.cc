#include "cosim/camera_video.h"

#include <fmt/format.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "camera/opencv_camera.h"
#include "core/error.h"

namespace vfg::cosim {

CameraVideo::CameraVideo(const std::filesystem::path& file, const cam::CameraConfig& camera)
    : camera_(camera), writer_(std::make_unique<cv::VideoWriter>()) {
  const cv::Size size(camera.intrinsics.width, camera.intrinsics.height);
  writer_->open(file.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'), camera.timing.fps,
                size);
  if (!writer_->isOpened())
    throw vfg::Error(fmt::format("{}: OpenCV cannot write an mp4v video here", file.string()));
}

CameraVideo::~CameraVideo() = default;

void CameraVideo::Add(const CapturedFrame& frame, const std::string& mode) {
  cv::Mat img = frame.image.rgb.clone();
  const cam::ObjectPoseMeasurement* m = cam::Measurement(frame.result);
  // Tag outlines: used (green) or detected but not used (orange).
  for (const cam::TagDetection& d : frame.detections) {
    const bool used =
        m && std::find(m->tag_ids.begin(), m->tag_ids.end(), d.id) != m->tag_ids.end();
    const cv::Scalar colour = used ? cv::Scalar(60, 220, 60) : cv::Scalar(0, 140, 255);
    for (int c = 0; c < 4; ++c)
      cv::line(img, d.corners[c], d.corners[(c + 1) % 4], colour, 2, cv::LINE_AA);
    cv::putText(img, std::to_string(d.id), d.centre, cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 2,
                cv::LINE_AA);
  }
  // Estimated object axes (0.1 m): x red, y green, z blue.
  if (m) {
    const Eigen::Isometry3d& X_CO = m->X_CO;
    std::vector<cv::Point3d> pts;
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.1, 0, 0),
                                     Eigen::Vector3d(0, 0.1, 0), Eigen::Vector3d(0, 0, 0.1)}) {
      const Eigen::Vector3d q = X_CO * p;
      pts.emplace_back(q.x(), q.y(), q.z());
    }
    std::vector<cv::Point2d> uv;
    cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                      cam::CameraMatrix(camera_.intrinsics),
                      cam::DistortionVector(camera_.distortion), uv);
    const cv::Scalar axes[3] = {{40, 40, 230}, {40, 200, 40}, {230, 90, 40}};
    for (int a = 0; a < 3; ++a)
      cv::arrowedLine(img, uv[0], uv[a + 1], axes[a], 2, cv::LINE_AA, 0, 0.15);
  }
  // Banner: this frame's vision result, the controller's mode, the time.
  const int h = 44;
  cv::rectangle(img, cv::Rect(0, 0, img.cols, h),
                m ? cv::Scalar(40, 120, 40) : cv::Scalar(40, 40, 170), cv::FILLED);
  const std::string status =
      m ? fmt::format("AVAILABLE  tags {}", fmt::join(m->tag_ids, ","))
        : fmt::format("UNAVAILABLE  {}", EnumName(std::get<cam::Unavailable>(frame.result).reason));
  cv::putText(img, status, cv::Point(8, 18), cv::FONT_HERSHEY_SIMPLEX, 0.55,
              cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  cv::putText(img, fmt::format("control target: {}", mode), cv::Point(8, 38),
              cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  const std::string time = fmt::format("t = {:6.2f} s", UsToSeconds(frame.t_capture_us));
  cv::putText(img, time, cv::Point(img.cols - 150, 18), cv::FONT_HERSHEY_SIMPLEX, 0.55,
              cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  writer_->write(img);
  ++frames_;
}

}  // namespace vfg::cosim
