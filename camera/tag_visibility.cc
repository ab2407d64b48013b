#include "camera/tag_visibility.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "camera/opencv_camera.h"

namespace vfg::cam {
namespace {

constexpr int kPointsPerEdge = 8;  // edges curve under distortion: sample them

}  // namespace

std::vector<TagVisibility> ComputeTagVisibility(const CameraConfig& camera, const TagLayout& layout,
                                                const Eigen::Isometry3d& X_CO, const cv::Mat& mask,
                                                std::uint16_t object_id) {
  const Intrinsics& k = camera.intrinsics;
  const cv::Mat K = CameraMatrix(k), dist = DistortionVector(camera.distortion);
  // Tags are drawn on a canvas with a margin so that off-image parts count toward the area.
  const int margin_x = k.width, margin_y = k.height;
  cv::Mat canvas(k.height + 2 * margin_y, k.width + 2 * margin_x, CV_8UC1);

  // Area of `quad_T` (a square in the tag frame) projected, its in-image part and the part the
  // mask shows as the object.
  struct Coverage {
    double total = 0, in_frame = 0, visible = 0;
  };
  const auto cover = [&](const Eigen::Isometry3d& X_CT,
                         const std::array<Eigen::Vector3d, 4>& quad_T,
                         std::vector<cv::Point2d>* projected) {
    std::vector<cv::Point3d> outline;
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector3d a = quad_T[c], b = quad_T[(c + 1) % 4];
      for (int s = 0; s < kPointsPerEdge; ++s) {
        const Eigen::Vector3d p = X_CT * (a + (b - a) * (static_cast<double>(s) / kPointsPerEdge));
        outline.emplace_back(p.x(), p.y(), p.z());
      }
    }
    cv::projectPoints(outline, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, dist, *projected);
    std::vector<cv::Point> polygon;
    for (const cv::Point2d& p : *projected)
      polygon.emplace_back(cvRound(p.x) + margin_x, cvRound(p.y) + margin_y);
    // Only the polygon's bounding box is cleared, filled and counted (the rest stays unread).
    const cv::Rect canvas_rect(0, 0, canvas.cols, canvas.rows);
    const cv::Rect box = cv::boundingRect(polygon) & canvas_rect;
    Coverage cov;
    if (box.empty()) return cov;
    canvas(box).setTo(0);
    cv::fillPoly(canvas, std::vector<std::vector<cv::Point>>{polygon}, cv::Scalar(255));
    const cv::Rect image_rect(margin_x, margin_y, k.width, k.height);
    const cv::Rect in_image = box & image_rect;
    cov.total = cv::countNonZero(canvas(box));
    if (in_image.empty()) return cov;
    const cv::Mat inside = canvas(in_image);
    const cv::Mat shown = mask(in_image - image_rect.tl());
    cov.in_frame = cv::countNonZero(inside);
    cov.visible = cv::countNonZero((shown == object_id) & inside);
    return cov;
  };

  std::vector<TagVisibility> out;
  for (const TagPlacement& tag : layout.tags) {
    TagVisibility v;
    v.id = tag.id;
    const Eigen::Isometry3d X_CT = X_CO * tag.X_OT;
    // In front of the camera (every corner of the printed tag beyond the near plane) and with
    // its printed side (-z_T) toward the camera.
    const auto printed = TagCornersInTag(tag.size_m * 10.0 / 8.0);
    bool in_front = true;
    for (const Eigen::Vector3d& c : printed)
      in_front = in_front && (X_CT * c).z() > camera.clip.near_m;
    const Eigen::Vector3d outward = -X_CT.linear().col(2);
    v.faces_camera = in_front && outward.dot(-X_CT.translation()) > 0.0;
    std::vector<cv::Point2d> projected;
    if (!in_front) {
      out.push_back(v);
      continue;
    }
    const Coverage black = cover(X_CT, TagCornersInTag(tag.size_m), &projected);
    for (int c = 0; c < 4; ++c)
      v.corners_px[c] =
          Eigen::Vector2d(projected[c * kPointsPerEdge].x, projected[c * kPointsPerEdge].y);
    if (!v.faces_camera) {
      out.push_back(v);
      continue;
    }
    v.area_px = black.total;
    v.in_frame_fraction = black.total > 0 ? black.in_frame / black.total : 0.0;
    v.visible_fraction = black.total > 0 ? black.visible / black.total : 0.0;
    std::vector<cv::Point2d> unused;
    const Coverage whole = cover(X_CT, printed, &unused);
    v.visible_fraction_with_quiet_zone = whole.total > 0 ? whole.visible / whole.total : 0.0;
    out.push_back(v);
  }
  return out;
}

}  // namespace vfg::cam
