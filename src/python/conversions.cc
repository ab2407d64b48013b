#include <fmt/format.h>

#include "python_module.h"

namespace vfg::python {

py::object JsonToPython(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

py::dict TraceToDict(const cosim::Trace& trace) {
  py::dict columns;
  const std::size_t rows = trace.rows();
  for (std::size_t c = 0; c < trace.columns().size(); ++c) {
    py::array_t<double> values(static_cast<py::ssize_t>(rows));
    double* out = values.mutable_data();
    for (std::size_t r = 0; r < rows; ++r) out[r] = trace.at(r, c);
    columns[py::str(trace.columns()[c])] = values;
  }
  return columns;
}

py::dict PoseToDict(const Eigen::Isometry3d& X) {
  py::dict d;
  d["position"] = Eigen::Vector3d(X.translation());
  d["rotation"] = Eigen::Matrix3d(X.linear());
  return d;
}

Eigen::Isometry3d PoseFromPython(const py::handle& pose, const char* what) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  // A pair (R, t) is a tuple or a two-entry list; anything else must be a 4 x 4 matrix.
  const bool pair_like = py::isinstance<py::tuple>(pose) || py::isinstance<py::list>(pose);
  if (pair_like && py::len(pose) == 2) {
    const py::sequence pair = py::reinterpret_borrow<py::sequence>(pose);
    X.linear() = pair[0].cast<Eigen::Matrix3d>();
    X.translation() = pair[1].cast<Eigen::Vector3d>();
  } else {
    X.matrix() = pose.cast<Eigen::Matrix4d>();
  }
  if (!X.matrix().allFinite())
    throw py::value_error(fmt::format("{}: the pose is not finite", what));
  const double orthogonality =
      (X.linear().transpose() * X.linear() - Eigen::Matrix3d::Identity()).norm();
  if (orthogonality > 1e-6 || X.linear().determinant() < 0.0)
    throw py::value_error(fmt::format(
        "{}: the rotation is not a rotation matrix (|R^T R - I| = {:.2e})", what, orthogonality));
  return X;
}

py::array ImageView(const cv::Mat& image, py::handle owner) {
  const auto h = static_cast<py::ssize_t>(image.rows), w = static_cast<py::ssize_t>(image.cols);
  const auto row = static_cast<py::ssize_t>(image.step[0]);
  py::array view;
  switch (image.type()) {
    case CV_8UC3:
      view = py::array(py::dtype::of<std::uint8_t>(), {h, w, py::ssize_t{3}},
                       {row, py::ssize_t{3}, py::ssize_t{1}}, image.data, owner);
      break;
    case CV_32FC1:
      view = py::array(py::dtype::of<float>(), {h, w}, {row, py::ssize_t{4}}, image.data, owner);
      break;
    case CV_16UC1:
      view = py::array(py::dtype::of<std::uint16_t>(), {h, w}, {row, py::ssize_t{2}}, image.data,
                       owner);
      break;
    default:
      throw py::type_error(fmt::format("no numpy view for OpenCV image type {}", image.type()));
  }
  view.attr("setflags")(py::arg("write") = false);
  return view;
}

py::array RgbView(const cv::Mat& bgr, py::handle owner) {
  const auto h = static_cast<py::ssize_t>(bgr.rows), w = static_cast<py::ssize_t>(bgr.cols);
  py::array view(py::dtype::of<std::uint8_t>(), {h, w, py::ssize_t{3}},
                 {static_cast<py::ssize_t>(bgr.step[0]), py::ssize_t{3}, py::ssize_t{-1}},
                 bgr.data + 2, owner);
  view.attr("setflags")(py::arg("write") = false);
  return view;
}

}  // namespace vfg::python
