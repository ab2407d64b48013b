#include "frame.h"

namespace vfg::python {

namespace {

Frame FrameHeader(const cosim::CapturedFrame& f) {
  Frame frame;
  frame.index = f.index;
  frame.t_capture_s = UsToSeconds(f.t_capture_us);
  frame.X_WC = f.X_WC;
  frame.region = f.image.region;
  frame.extent = f.extent;
  return frame;
}

py::object ImageOrNone(const cv::Mat& image, py::handle owner) {
  return image.empty() ? py::object(py::none()) : py::object(ImageView(image, owner));
}

}  // namespace

Frame SharedFrame(const cosim::CapturedFrame& f) {
  Frame frame = FrameHeader(f);
  frame.bgr = f.image.rgb;
  frame.depth = f.image.depth;
  frame.mask = f.image.mask;
  return frame;
}

Frame CopiedFrame(const cosim::CapturedFrame& f) {
  Frame frame = FrameHeader(f);
  frame.bgr = f.image.rgb.clone();
  frame.depth = f.image.depth.clone();
  frame.mask = f.image.mask.clone();
  return frame;
}

Camera CameraOf(const cosim::CameraSetup& setup) {
  const cam::CameraConfig& c = setup.camera;
  Camera camera;
  camera.width = c.intrinsics.width;
  camera.height = c.intrinsics.height;
  camera.K = c.intrinsics.K();
  camera.distortion = c.distortion.Coefficients();
  camera.tag_family = setup.tags.family;
  for (const cam::TagPlacement& tag : setup.tags.tags) {
    const std::array<Eigen::Vector3d, 4> corners = cam::TagCornersInObject(tag);
    Eigen::Matrix<double, 4, 3, Eigen::RowMajor> m;
    for (int i = 0; i < 4; ++i) m.row(i) = corners[static_cast<std::size_t>(i)].transpose();
    camera.tag_corners[tag.id] = m;
  }
  return camera;
}

void BindFrame(py::module_& m) {
  py::class_<Frame, std::shared_ptr<Frame>>(m, "Frame",
                                            "One camera capture: images as numpy arrays (views, "
                                            "read-only), index, capture time, camera pose.")
      .def_property_readonly(
          "rgb", [](py::object self) { return RgbView(self.cast<Frame&>().bgr, self); },
          "colour, H x W x 3 uint8 in R G B order (a view with a negative channel stride)")
      .def_property_readonly(
          "bgr", [](py::object self) { return ImageView(self.cast<Frame&>().bgr, self); },
          "colour, H x W x 3 uint8 in OpenCV's B G R order (a plain view)")
      .def_property_readonly(
          "depth", [](py::object self) { return ImageOrNone(self.cast<Frame&>().depth, self); },
          "camera-frame z [m], H x W float32, 0 = no surface (None unless rendered)")
      .def_property_readonly(
          "mask", [](py::object self) { return ImageOrNone(self.cast<Frame&>().mask, self); },
          "instance ids, H x W uint16, 0 = background (None unless rendered)")
      .def_property_readonly(
          "region",
          [](const Frame& f) {
            return py::make_tuple(f.region.x, f.region.y, f.region.width, f.region.height);
          },
          "(x, y, width, height) of the camera image the images hold: the whole image, or a "
          "region of interest (estimation.roi; image pixel (u, v) is at [v - y, u - x])")
      .def_property_readonly(
          "extent",
          [](const Frame& f) {
            return f.extent == cosim::CaptureExtent::kRegion ? "region" : "whole";
          },
          "'whole' (the camera's whole image) or 'region' (a region of interest: see region)")
      .def_property_readonly(
          "whole_reason",
          [](const Frame& f) -> py::object {
            if (f.extent == cosim::CaptureExtent::kRegion) return py::none();
            return py::str(EnumName(f.extent));
          },
          "why the frame is the whole image, with the names of summary.json's capture_extents: "
          "'off' (regions off: the default of Episode, estimation.roi.mode off, or an estimator "
          "that takes whole images), 'no_measurement' (no valid pose to predict a region from), "
          "'periodic_check', 'no_tag_predicted', 'region_too_large'; None for a region")
      .def_readonly("index", &Frame::index)
      .def_readonly("t_capture", &Frame::t_capture_s, "capture time [s]")
      .def_property_readonly(
          "X_WC", [](const Frame& f) { return Eigen::Matrix4d(f.X_WC.matrix()); },
          "camera pose in the world at mid-exposure (4 x 4; OpenCV camera axes)")
      .def("__repr__", [](const Frame& f) {
        return "<vfgrasp.Frame " + std::to_string(f.index) + " at " +
               std::to_string(f.t_capture_s) + " s, " + std::to_string(f.bgr.cols) + "x" +
               std::to_string(f.bgr.rows) + ">";
      });
  py::class_<Camera>(m, "Camera", "The camera model and the object's tags (for estimators).")
      .def_readonly("width", &Camera::width)
      .def_readonly("height", &Camera::height)
      .def_readonly("K", &Camera::K, "3 x 3 camera matrix")
      .def_readonly("distortion", &Camera::distortion, "k1, k2, p1, p2, k3 (OpenCV's order)")
      .def_readonly("tag_family", &Camera::tag_family)
      .def_readonly("tag_corners", &Camera::tag_corners,
                    "{tag id: 4 x 3 black-square corners in the object frame [m]}, in the "
                    "AprilTag detector's order (as render()['tags'][i]['corners_px'])");
}

}  // namespace vfg::python
