#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>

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

namespace {

constexpr double kRotationTolerance = 1e-6;   // |R^T R - I| of a rotation given from Python
constexpr double kBottomRowTolerance = 1e-9;  // |bottom row - (0 0 0 1)| of a 4 x 4 pose
constexpr std::size_t kShownChars = 40;       // of a value's repr in a message

std::string ShortRepr(const py::handle& value) {
  std::string text = py::repr(value).cast<std::string>();
  if (text.size() > kShownChars) text = text.substr(0, kShownChars) + "...";
  return text;
}

std::string ShapeText(const py::array& a) {
  std::vector<std::string> dims;
  for (py::ssize_t i = 0; i < a.ndim(); ++i) dims.push_back(std::to_string(a.shape(i)));
  return "(" + fmt::format("{}", fmt::join(dims, ", ")) + (dims.size() == 1 ? ",)" : ")");
}

std::string ShapeText(const std::vector<py::ssize_t>& shape) {
  return "(" + fmt::format("{}", fmt::join(shape, ", ")) + (shape.size() == 1 ? ",)" : ")");
}

// The first non-finite entry of an array, as "nan at flat index 2"; "" if all are finite.
std::string NonFinite(const Numbers& a) {
  const double* data = a.data();
  for (py::ssize_t i = 0; i < a.size(); ++i)
    if (!std::isfinite(data[i])) return fmt::format("{} at flat index {}", data[i], i);
  return "";
}

}  // namespace

std::string Describe(const py::handle& value) {
  if (value.is_none()) return "None";
  const std::string type = py::type::of(value).attr("__name__").cast<std::string>();
  if (py::isinstance<py::array>(value)) {
    const py::array a = py::reinterpret_borrow<py::array>(value);
    return fmt::format("a numpy array of shape {} and dtype {}", ShapeText(a),
                       py::str(a.dtype()).cast<std::string>());
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    const py::sequence items = py::reinterpret_borrow<py::sequence>(value);
    if (items.size() == 0) return "an empty " + type;
    return fmt::format("a {} of length {} (first item: {})", type, items.size(),
                       Describe(items[0]));
  }
  if (py::isinstance<py::str>(value)) return "the str " + ShortRepr(value);
  const bool vowel = std::string("aeiou").find(type.front()) != std::string::npos;
  return fmt::format("{} {} {}", vowel ? "an" : "a", type, ShortRepr(value));
}

Numbers NumberArray(const py::handle& value, const std::vector<py::ssize_t>& shape,
                    const std::string& what, const std::string& expected) {
  const auto fail = [&](auto error, const std::string& why) {
    throw decltype(error)(fmt::format("{} must be {}; got {}{}", what, expected, Describe(value),
                                      why.empty() ? "" : " (" + why + ")"));
  };
  // Strings, bytes and mappings would convert (numpy parses "0"), but are not numbers.
  if (value.is_none() || py::isinstance<py::str>(value) || py::isinstance<py::bytes>(value) ||
      py::isinstance<py::dict>(value))
    fail(py::type_error(""), "");
  py::array a;
  try {
    a = py::module_::import("numpy").attr("asarray")(value);
  } catch (py::error_already_set& e) {
    fail(py::type_error(""), e.what());
  }
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    fail(py::type_error(""), fmt::format("its entries are of dtype {}, not numbers",
                                         py::str(a.dtype()).cast<std::string>()));
  bool same = a.ndim() == static_cast<py::ssize_t>(shape.size());
  for (py::ssize_t i = 0; same && i < a.ndim(); ++i)
    same = a.shape(i) == shape[static_cast<std::size_t>(i)];
  if (!same)
    fail(py::value_error(""), fmt::format("shape {}, expected {}", ShapeText(a), ShapeText(shape)));
  Numbers numbers = Numbers::ensure(a);
  if (!numbers) throw py::error_already_set();
  if (const std::string bad = NonFinite(numbers); !bad.empty()) fail(py::value_error(""), bad);
  return numbers;
}

Eigen::Isometry3d PoseFromPython(const py::handle& pose, const std::string& what) {
  const std::string expected =
      "a rigid transform X_CO: a 4 x 4 matrix with bottom row 0 0 0 1, or a pair (R, t) of a "
      "3 x 3 rotation and a 3-vector";
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  // A pair (R, t) is a tuple or a two-entry list; anything else must be a 4 x 4 matrix.
  const bool pair_like = py::isinstance<py::tuple>(pose) || py::isinstance<py::list>(pose);
  if (pair_like && py::len(pose) == 2) {
    const py::sequence pair = py::reinterpret_borrow<py::sequence>(pose);
    const auto R = NumberArray(pair[0], {3, 3}, what + ": R of (R, t)", "a 3 x 3 rotation matrix");
    const auto t = NumberArray(pair[1], {3}, what + ": t of (R, t)", "3 finite numbers");
    X.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R.data());
    X.translation() = Eigen::Map<const Eigen::Vector3d>(t.data());
  } else {
    const auto M = NumberArray(pose, {4, 4}, what, expected);
    const Eigen::Matrix4d m =
        Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(M.data());
    const double off = (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm();
    if (off > kBottomRowTolerance)
      throw py::value_error(fmt::format("{} must be {}; got a bottom row [{}]", what, expected,
                                        fmt::join(m.row(3), ", ")));
    X.matrix() = m;
    X.matrix().row(3) << 0, 0, 0, 1;
  }
  const double orthogonality =
      (X.linear().transpose() * X.linear() - Eigen::Matrix3d::Identity()).norm();
  const double det = X.linear().determinant();
  if (!(orthogonality <= kRotationTolerance) || det < 0.0)
    throw py::value_error(fmt::format(
        "{}: the rotation must be orthonormal (|R^T R - I| <= {:.0e}) with det R = +1; got "
        "|R^T R - I| = {:.2e}, det R = {:.3g}",
        what, kRotationTolerance, orthogonality, det));
  return X;
}

std::string PathFromPython(const py::handle& path, const std::string& what) {
  const py::module_ os = py::module_::import("os");
  if (!py::isinstance<py::str>(path) && !py::hasattr(path, "__fspath__"))
    throw py::type_error(
        fmt::format("{} must be a path (a str or an os.PathLike such as "
                    "pathlib.Path); got {}",
                    what, Describe(path)));
  // os.fsdecode: a PathLike of bytes as the file system's text.
  return os.attr("fsdecode")(os.attr("fspath")(path)).cast<std::string>();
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
