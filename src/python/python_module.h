#pragma once
// Shared declarations of the Python module's translation units (src/python/).

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "cosim/trace.h"

namespace vfg::python {

namespace py = pybind11;

/// A JSON value as the Python object json.loads would give.
py::object JsonToPython(const nlohmann::json& j);
/// A trace as {column name: float64 array} (copies).
py::dict TraceToDict(const cosim::Trace& trace);
/// {"position": (3,), "rotation": (3, 3)} of a rigid transform.
py::dict PoseToDict(const Eigen::Isometry3d& X);
/// A 4 x 4 homogeneous matrix, or a (R, t) pair, as an isometry; throws py::value_error.
Eigen::Isometry3d PoseFromPython(const py::handle& pose, const char* what);

/// A view of an OpenCV image (8UC3 -> H x W x 3 uint8, 32FC1 -> H x W float32, 16UC1 ->
/// H x W uint16) that keeps `owner` alive; read-only.
py::array ImageView(const cv::Mat& image, py::handle owner);
/// The colour channels of a B G R image in R G B order, as a view (negative channel stride).
py::array RgbView(const cv::Mat& bgr, py::handle owner);

void BindScenario(py::module_& m);
void BindFrame(py::module_& m);
void BindController(py::module_& m);
void BindEstimator(py::module_& m);
void BindEpisode(py::module_& m);

}  // namespace vfg::python
