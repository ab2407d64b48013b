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
/// What a Python value is, for error messages: "None", "the str 'abc'", "a list of length 18
/// (first item: the str '0')", "a numpy array of shape (5,) and dtype float64", "an int 3".
std::string Describe(const py::handle& value);
/// A C-ordered float64 array.
using Numbers = py::array_t<double, py::array::c_style | py::array::forcecast>;
/// `value` (a sequence or array of plain numbers: no strings, booleans or objects) as a C-ordered
/// float64 array of exactly `shape`, all finite. Otherwise throws py::type_error (not numbers) or
/// py::value_error (shape, non-finite): "WHAT must be EXPECTED; got DESCRIPTION".
Numbers NumberArray(const py::handle& value, const std::vector<py::ssize_t>& shape,
                    const std::string& what, const std::string& expected);
/// A rigid transform X_CO given as a 4 x 4 homogeneous matrix (bottom row 0 0 0 1) or a pair
/// (R, t) (3 x 3, 3), with R orthonormal and det R = +1; throws py::type_error /
/// py::value_error naming `what` and what was expected.
Eigen::Isometry3d PoseFromPython(const py::handle& pose, const std::string& what);
/// A path argument: a str or an os.PathLike (pathlib.Path, ...); throws py::type_error naming
/// `what` otherwise.
std::string PathFromPython(const py::handle& path, const std::string& what);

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
