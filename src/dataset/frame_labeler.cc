#include "dataset/frame_labeler.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/rotation.h"
#include "cosim/scene_builder.h"

namespace vfg::dataset {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// Convex hull of a few points (Andrew's monotone chain), counter-clockwise in image axes.
std::vector<cv::Point2d> ConvexHull(std::vector<cv::Point2d> p) {
  std::sort(p.begin(), p.end(), [](const cv::Point2d& a, const cv::Point2d& b) {
    return a.x < b.x || (a.x == b.x && a.y < b.y);
  });
  if (p.size() < 3) return p;
  const auto cross = [](const cv::Point2d& o, const cv::Point2d& a, const cv::Point2d& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
  };
  std::vector<cv::Point2d> h(2 * p.size());
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (n >= 2 && cross(h[n - 2], h[n - 1], p[i]) <= 0.0) --n;
    h[n++] = p[i];
  }
  for (std::size_t i = p.size() - 1, lower = n + 1; i-- > 0;) {
    while (n >= lower && cross(h[n - 2], h[n - 1], p[i]) <= 0.0) --n;
    h[n++] = p[i];
  }
  h.resize(n - 1);
  return h;
}

double AngleDeg(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return Degrees(RotationDistance(A, B));
}

const cam::TagRejection* FindRejection(const std::vector<cam::TagRejection>& list, int id) {
  for (const cam::TagRejection& r : list)
    if (r.id == id) return &r;
  return nullptr;
}

}  // namespace

FrameLabeler::FrameLabeler(const cam::CameraConfig& camera, const model::RigidObjectModel& object,
                           const cam::TagLayout& tags, const BopModel& bop_model,
                           const DatasetConfig& config)
    : camera_(camera),
      tags_(tags),
      bop_(bop_model),
      thresholds_(config.outcome),
      depth_scale_(config.depth_scale),
      hull_O_(object.mesh.vertices),
      renderer_(camera) {
  if (!camera.distortion.IsZero())
    throw vfg::Error(
        fmt::format("camera '{}': datasets need a camera without lens distortion", camera.name));
  // The object alone: its mesh and its tags, poses set per frame.
  cam::Material m;
  m.rgb = object.rgba.head<3>().cast<float>();
  alone_.shapes.push_back(cam::SceneShape::MeshShape(
      cosim::RenderMesh(object.mesh), Eigen::Isometry3d::Identity(), m, cosim::instance::kObject));
  for (const cam::TagPlacement& t : tags.tags) {
    cam::SceneTag tag;
    tag.tag_id = t.id;
    tag.size_m = t.size_m;
    tag.instance_id = cosim::instance::kObject;
    alone_.tags.push_back(tag);
  }
  const cam::Intrinsics& k = camera.intrinsics;
  labels_.depth.create(k.height, k.width, CV_16UC1);
  labels_.mask.create(k.height, k.width, CV_8UC1);
  labels_.mask_visib.create(k.height, k.width, CV_8UC1);
}

FrameLabeler::~FrameLabeler() = default;

const FrameLabels& FrameLabeler::Label(const cosim::CapturedFrame& frame, control::ControlMode mode,
                                       const std::vector<sim::ContactState>& contacts) {
  const cam::Intrinsics& k = camera_.intrinsics;
  if (frame.image.depth.empty() || frame.image.mask.empty() || frame.image.rgb.cols != k.width ||
      frame.image.rgb.rows != k.height)
    throw vfg::Error("dataset: a camera frame came without depth and mask or with another size");
  FrameLabels& l = labels_;
  l.camera = name_;
  l.K = camera_.intrinsics.K();
  l.camera_frame = frame.index;
  l.t_capture_s = UsToSeconds(frame.t_capture_us);
  l.X_CW = frame.X_WC.inverse();
  const Eigen::Isometry3d X_CO = l.X_CW * frame.X_WO_true;
  l.X_CM = X_CO * bop_.X_OM;
  l.mode = mode;
  l.contacts = contacts;
  l.rgb = &frame.image.rgb;

  RenderSilhouette(frame, X_CO);
  ComputeBopImages(frame.image.depth, frame.image.mask);
  LabelTags(frame, X_CO);
  LabelPose(frame);
  return l;
}

void FrameLabeler::RenderSilhouette(const cosim::CapturedFrame& frame,
                                    const Eigen::Isometry3d& X_CO) {
  // The object alone, from the frame's camera pose: its silhouette inside the image.
  alone_.shapes[0].X_WS = frame.X_WO_true;
  for (std::size_t i = 0; i < tags_.tags.size(); ++i)
    alone_.tags[i].X_WT = frame.X_WO_true * tags_.tags[i].X_OT;
  try {
    renderer_.Render(alone_, frame.X_WC, cam::RenderOutputs::kRgbDepthMask, &alone_frame_);
  } catch (const vfg::Error& e) {
    throw vfg::Error(
        fmt::format("camera '{}': the object-only render of frame {} (t = {} s) "
                    "cannot be drawn: {}",
                    name_, frame.index, UsToSeconds(frame.t_capture_us), e.what()));
  }

  // The part outside the image (BOP counts it in px_count_all and bbox_obj): the object is
  // convex, so its silhouette is the convex hull of its projected vertices; count the pixel
  // centres inside the hull that lie outside the image.
  const cam::Intrinsics& k = camera_.intrinsics;
  outside_count_ = 0;
  outside_box_ = {};
  std::vector<cv::Point2d> projected;
  bool reaches_border = false;
  for (const Eigen::Vector3d& v : hull_O_) {
    const Eigen::Vector3d p = X_CO * v;
    if (p.z() <= camera_.clip.near_m) return;  // clipped by the near plane: in-image part only
    projected.emplace_back(k.fx * p.x() / p.z() + k.cx, k.fy * p.y() / p.z() + k.cy);
    const cv::Point2d& q = projected.back();
    reaches_border =
        reaches_border || q.x < 0.0 || q.y < 0.0 || q.x > k.width - 1.0 || q.y > k.height - 1.0;
  }
  if (!reaches_border) return;
  ++truncated_frames_;
  const std::vector<cv::Point2d> hull = ConvexHull(projected);
  double y_lo = hull[0].y, y_hi = hull[0].y;
  for (const cv::Point2d& q : hull) y_lo = std::min(y_lo, q.y), y_hi = std::max(y_hi, q.y);
  for (int y = static_cast<int>(std::ceil(y_lo)); y <= static_cast<int>(std::floor(y_hi)); ++y) {
    // Where the row's centre line crosses the hull's edges.
    double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo;
    for (std::size_t i = 0; i < hull.size(); ++i) {
      const cv::Point2d a = hull[i], b = hull[(i + 1) % hull.size()];
      if (y < std::min(a.y, b.y) || y > std::max(a.y, b.y)) continue;
      const double xa = a.y == b.y ? a.x : a.x + (b.x - a.x) * (y - a.y) / (b.y - a.y);
      const double xb = a.y == b.y ? b.x : xa;
      x_lo = std::min({x_lo, xa, xb});
      x_hi = std::max({x_hi, xa, xb});
    }
    const long first = static_cast<long>(std::ceil(x_lo)),
               last = static_cast<long>(std::floor(x_hi));
    if (first > last) continue;
    const bool row_inside = y >= 0 && y < k.height;
    // Pixels of [first, last] outside [0, width - 1] (all of them on rows outside the image).
    std::int64_t count = 0;
    if (!row_inside) {
      count = last - first + 1;
    } else {
      count += std::max(0L, std::min(last, -1L) - first + 1);
      count += std::max(0L, last - std::max(first, static_cast<long>(k.width)) + 1);
    }
    if (count == 0) continue;
    outside_count_ += count;
    outside_box_.Add(static_cast<int>(first), y);
    outside_box_.Add(static_cast<int>(last), y);
  }
}

void FrameLabeler::ComputeBopImages(const cv::Mat& depth_m, const cv::Mat& ids) {
  FrameLabels& l = labels_;
  GtInfo& info = l.info;
  info = GtInfo{};
  const double to_units = 1e3 / depth_scale_;
  PixelBox all, visible;
  std::int64_t in_image = 0;
  for (int y = 0; y < depth_m.rows; ++y) {
    const float* z = depth_m.ptr<float>(y);
    const std::uint16_t* id = ids.ptr<std::uint16_t>(y);
    const std::uint16_t* alone = alone_frame_.mask.ptr<std::uint16_t>(y);
    std::uint16_t* d = l.depth.ptr<std::uint16_t>(y);
    std::uint8_t* m = l.mask.ptr<std::uint8_t>(y);
    std::uint8_t* mv = l.mask_visib.ptr<std::uint8_t>(y);
    for (int x = 0; x < depth_m.cols; ++x) {
      // Depth in units of depth_scale mm, rounded half to even as numpy does; 0 = none.
      std::uint16_t units = 0;
      if (z[x] > 0.0f) {
        const double q = std::nearbyint(static_cast<double>(z[x]) * to_units);
        if (q >= 1.0 && q <= 65535.0) units = static_cast<std::uint16_t>(q);
      }
      d[x] = units;
      const bool object = alone[x] == cosim::instance::kObject;
      const bool seen = object && id[x] == cosim::instance::kObject;
      m[x] = object ? 255 : 0;
      mv[x] = seen ? 255 : 0;
      if (object) {
        ++in_image;
        all.Add(x, y);
        if (units > 0) ++info.px_count_valid;
      }
      if (seen) {
        ++info.px_count_visib;
        visible.Add(x, y);
      }
    }
  }
  info.px_count_all = in_image + outside_count_;
  if (outside_count_ > 0) {
    all.Add(outside_box_.x_min, outside_box_.y_min);
    all.Add(outside_box_.x_max, outside_box_.y_max);
  }
  if (info.px_count_all > 0) info.bbox_obj = all.Bop();
  info.visib_fract = info.px_count_all > 0 ? static_cast<double>(info.px_count_visib) /
                                                 static_cast<double>(info.px_count_all)
                                           : 0.0;
  // The toolkit gives both boxes only when some pixel is visible.
  if (info.px_count_visib > 0) {
    info.bbox_visib = visible.Bop();
  } else {
    info.bbox_obj = {-1, -1, -1, -1};
  }
}

void FrameLabeler::LabelTags(const cosim::CapturedFrame& frame, const Eigen::Isometry3d& X_CO) {
  FrameLabels& l = labels_;
  const std::vector<cam::TagVisibility> truth =
      cam::ComputeTagVisibility(camera_, tags_, X_CO, frame.image.mask, cosim::instance::kObject);
  const std::size_t n = tags_.tags.size();
  // Which tags lie wholly in front of the camera (their true corners mean something).
  std::vector<bool> in_front(n, true);
  for (std::size_t i = 0; i < n; ++i)
    for (const Eigen::Vector3d& c : cam::TagCornersInObject(tags_.tags[i]))
      in_front[i] = in_front[i] && (X_CO * c).z() > camera_.clip.near_m;

  const cam::ObjectPoseMeasurement* measurement = cam::Measurement(frame.result);
  const std::vector<cam::TagRejection>& rejected =
      measurement ? measurement->rejected : std::get<cam::Unavailable>(frame.result).rejected;
  const Eigen::Matrix3d K = camera_.intrinsics.K();
  const cv::Mat K_cv =
      (cv::Mat_<double>(3, 3) << K(0, 0), 0, K(0, 2), 0, K(1, 1), K(1, 2), 0, 0, 1);

  l.detections.clear();
  for (const cam::TagDetection& d : frame.detections) {
    DetectionLabel dl;
    dl.detection = d;
    dl.corner_rms_error_px = dl.translation_error_mm = dl.rotation_error_deg = kNaN;
    // The layout tag under the detection's centre (the largest if several overlap).
    double best_area = -1.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!truth[i].faces_camera) continue;
      std::vector<cv::Point2f> quad;
      for (const Eigen::Vector2d& c : truth[i].corners_px)
        quad.emplace_back(static_cast<float>(c.x()), static_cast<float>(c.y()));
      const cv::Point2f centre(static_cast<float>(d.centre.x), static_cast<float>(d.centre.y));
      if (cv::pointPolygonTest(quad, centre, false) >= 0 && truth[i].area_px > best_area) {
        best_area = truth[i].area_px;
        dl.on_tag = truth[i].id;
      }
    }
    // Errors against the layout tag with the detected id.
    std::size_t g = n;
    for (std::size_t i = 0; i < n; ++i)
      if (tags_.tags[i].id == d.id) g = i;
    if (g < n && in_front[g]) {
      double sum = 0.0;
      for (int c = 0; c < 4; ++c)
        sum += (Eigen::Vector2d(d.corners[static_cast<std::size_t>(c)].x,
                                d.corners[static_cast<std::size_t>(c)].y) -
                truth[g].corners_px[static_cast<std::size_t>(c)])
                   .squaredNorm();
      dl.corner_rms_error_px = std::sqrt(sum / 4.0);
      // Single-tag pose (IPPE, both solutions; the one nearer the truth).
      std::vector<cv::Point3d> object_points;
      for (const Eigen::Vector3d& p : cam::TagCornersInTag(tags_.tags[g].size_m))
        object_points.emplace_back(p.x(), p.y(), p.z());
      std::vector<cv::Point2d> image_points(d.corners.begin(), d.corners.end());
      std::vector<cv::Mat> rvecs, tvecs;
      const Eigen::Isometry3d X_CT = X_CO * tags_.tags[g].X_OT;
      try {
        cv::solvePnPGeneric(object_points, image_points, K_cv, cv::noArray(), rvecs, tvecs, false,
                            cv::SOLVEPNP_IPPE_SQUARE);
      } catch (const cv::Exception&) {
        rvecs.clear();  // a degenerate quad: no pose, errors stay NaN
      }
      for (std::size_t s = 0; s < rvecs.size(); ++s) {
        cv::Mat R_cv;
        cv::Rodrigues(rvecs[s], R_cv);
        Eigen::Matrix3d R;
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) R(r, c) = R_cv.at<double>(r, c);
        const Eigen::Vector3d t(tvecs[s].at<double>(0), tvecs[s].at<double>(1),
                                tvecs[s].at<double>(2));
        const double rot = AngleDeg(R, X_CT.linear());
        if (std::isnan(dl.rotation_error_deg) || rot < dl.rotation_error_deg) {
          dl.rotation_error_deg = rot;
          dl.translation_error_mm = 1e3 * (t - X_CT.translation()).norm();
        }
      }
    }
    const bool facing = g < n && truth[g].faces_camera;
    const bool accurate = dl.translation_error_mm <= thresholds_.tag_max_translation_error_mm &&
                          dl.rotation_error_deg <= thresholds_.tag_max_rotation_error_deg;
    if (dl.on_tag >= 0 && dl.on_tag == d.id)
      dl.outcome = accurate ? outcome::kCorrect : outcome::kCorrupted;
    else if (dl.on_tag >= 0)
      dl.outcome = outcome::kWrong;
    else if (facing)
      dl.outcome = outcome::kCorrupted;  // its id, but its corners are not on the tag
    else
      dl.outcome = outcome::kFalsePositive;
    // What the pose estimator did with it.
    if (measurement)
      dl.used_in_pose = std::find(measurement->tag_ids.begin(), measurement->tag_ids.end(), d.id) !=
                        measurement->tag_ids.end();
    if (const cam::TagRejection* r = FindRejection(rejected, d.id); r && !dl.used_in_pose) {
      dl.rejected_reason = EnumName(r->reason);
      dl.rejected_value = r->value;
      dl.rejected_measure = r->measure;
    }
    l.detections.push_back(std::move(dl));
  }

  l.tags.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    TagLabel& t = l.tags[i];
    t.truth = truth[i];
    t.detection = -1;
    for (std::size_t j = 0; j < l.detections.size() && t.detection < 0; ++j) {
      const DetectionLabel& d = l.detections[j];
      if (d.detection.id == truth[i].id &&
          (d.outcome == outcome::kCorrect || d.outcome == outcome::kCorrupted))
        t.detection = static_cast<int>(j);
    }
    bool seen_as_other = false;
    for (const DetectionLabel& d : l.detections)
      seen_as_other = seen_as_other || (d.outcome == outcome::kWrong && d.on_tag == truth[i].id);
    if (t.detection >= 0)
      t.outcome = l.detections[static_cast<std::size_t>(t.detection)].outcome;
    else if (seen_as_other)
      t.outcome = outcome::kWrong;
    else if (truth[i].faces_camera && truth[i].visible_fraction >= thresholds_.min_visible_fraction)
      t.outcome = outcome::kMissed;
    else
      t.outcome = outcome::kNotVisible;
  }
}

FrameLabeler::FrameLabeler(const cosim::CameraSetup& setup, const model::RigidObjectModel& object,
                           const BopModel& bop_model, const DatasetConfig& config)
    : FrameLabeler(setup.camera, object, setup.tags, bop_model, config) {
  name_ = setup.name;
  estimates_ = setup.role == cosim::CameraRole::kEstimate;
}

void FrameLabeler::LabelPose(const cosim::CapturedFrame& frame) {
  FrameLabels& l = labels_;
  PoseLabel& p = l.pose;
  p = PoseLabel{};
  bool any_visible = false, expected = false;
  for (const TagLabel& t : l.tags) {
    any_visible = any_visible || (t.truth.faces_camera && t.truth.visible_fraction > 0.0);
    expected = expected || (t.truth.faces_camera &&
                            t.truth.visible_fraction >= thresholds_.min_visible_fraction);
  }
  if (const cam::ObjectPoseMeasurement* m = cam::Measurement(frame.result)) {
    p.available = true;
    p.measurement = *m;
    p.X_CM_estimated = m->X_CO * bop_.X_OM;
    p.translation_error_mm = 1e3 * (p.X_CM_estimated.translation() - l.X_CM.translation()).norm();
    p.rotation_error_deg = AngleDeg(p.X_CM_estimated.linear(), l.X_CM.linear());
    const bool accurate = p.translation_error_mm <= thresholds_.pose_max_translation_error_mm &&
                          p.rotation_error_deg <= thresholds_.pose_max_rotation_error_deg;
    p.outcome = !any_visible ? outcome::kFalsePositive
                             : (accurate ? outcome::kCorrect : outcome::kCorrupted);
  } else {
    const cam::Unavailable& u = std::get<cam::Unavailable>(frame.result);
    p.reason = EnumName(u.reason);
    p.detail = u.detail;
    p.translation_error_mm = p.rotation_error_deg = kNaN;
    p.outcome = expected ? outcome::kMissed : outcome::kNone;
  }
  if (estimates_) return;
  p.outcome = outcome::kNotEstimated;
  for (TagLabel& t : l.tags)
    if (t.outcome == outcome::kMissed) t.outcome = outcome::kNotEstimated;
}

}  // namespace vfg::dataset
