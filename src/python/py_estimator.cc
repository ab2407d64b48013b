#include "py_estimator.h"

#include <fmt/format.h>

#include <chrono>

#include "callback.h"
#include "frame.h"

namespace vfg::python {
namespace {

cam::Unavailable MakeUnavailable(const cosim::CapturedFrame& frame, cam::UnavailableReason reason,
                                 const std::string& detail) {
  cam::Unavailable u;
  u.t_capture_us = frame.t_capture_us;
  u.reason = reason;
  u.detail = detail;
  return u;
}

class PythonEstimator final : public cosim::Estimator {
 public:
  PythonEstimator(SharedCallable fn, std::string name, const cosim::CameraSetup& setup)
      : fn_(std::move(fn)), name_(std::move(name)), camera_(CameraOf(setup)) {}

  cosim::Estimate Process(const cosim::CapturedFrame& frame) override {
    const auto t0 = std::chrono::steady_clock::now();
    cosim::Estimate estimate;
    {
      py::gil_scoped_acquire gil;
      try {
        py::object result = fn_.get()(std::make_shared<Frame>(SharedFrame(frame)), camera_);
        estimate.result = Result(result, frame);
      } catch (py::error_already_set& e) {
        throw CallbackError(name_, std::move(e));
      } catch (const py::builtin_exception& e) {
        throw AsCallbackError(name_, e);
      }
    }
    estimate.detect_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return estimate;
  }

 private:
  // None -> no_tag; (None, reason[, detail]) -> that reason; a pose -> the measurement.
  // Anything else: py::type_error / py::value_error saying what was expected.
  cam::PoseResult Result(const py::object& result, const cosim::CapturedFrame& frame) const {
    if (result.is_none())
      return MakeUnavailable(frame, cam::UnavailableReason::kNoTag, "the estimator returned None");
    if (py::isinstance<py::tuple>(result) && py::len(result) > 0) {
      const py::tuple t = result.cast<py::tuple>();
      if (t[0].is_none()) {
        if (t.size() < 2 || t.size() > 3)
          throw py::value_error(fmt::format(
              "estimator {}: an unavailable pose must be (None, reason) or (None, reason, "
              "detail); got a tuple of length {}",
              name_, t.size()));
        return Unavailable(t, frame);
      }
    }
    cam::ObjectPoseMeasurement m;
    m.t_capture_us = frame.t_capture_us;
    m.X_CO = PoseFromPython(result, "estimator " + name_ + ": the pose X_CO (the return value)");
    m.X_WO = frame.X_WC * m.X_CO;
    return m;
  }

  cam::Unavailable Unavailable(const py::tuple& t, const cosim::CapturedFrame& frame) const {
    const std::string reasons = EnumNameList<cam::UnavailableReason>();
    if (!py::isinstance<py::str>(t[1]))
      throw py::type_error(
          fmt::format("estimator {}: the reason of (None, reason) must be one of "
                      "{}; got {}",
                      name_, reasons, Describe(t[1])));
    const std::string name = t[1].cast<std::string>();
    const std::optional<cam::UnavailableReason> reason = ParseEnum<cam::UnavailableReason>(name);
    if (!reason)
      throw py::value_error(
          fmt::format("estimator {}: reason '{}' is not one of {}", name_, name, reasons));
    const std::string detail = t.size() == 3 ? py::str(t[2]).cast<std::string>() : "";
    return MakeUnavailable(frame, *reason, detail);
  }

  SharedCallable fn_;
  std::string name_;
  Camera camera_;
};

}  // namespace

cosim::EstimatorEntry PythonEstimatorEntry(py::object fn) {
  const std::string name = PluginName(fn);
  SharedCallable callable(std::move(fn));
  return {name, "a Python function", [callable, name](const cosim::EstimatorContext& c) {
            return std::make_unique<PythonEstimator>(callable, name, c.setup);
          }};
}

void BindEstimator(py::module_& m) {
  m.attr("UNAVAILABLE_REASONS") = py::cast([] {
    std::vector<std::string> names;
    for (const auto& e : NamesOf(cam::UnavailableReason{})) names.emplace_back(e.name);
    return names;
  }());
}

}  // namespace vfg::python
