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
      } catch (const py::cast_error& e) {
        RaiseInCallback(name_, PyExc_TypeError,
                        std::string("the estimator's return value: ") + e.what());
      } catch (const py::value_error& e) {
        RaiseInCallback(name_, PyExc_ValueError, e.what());
      }
    }
    estimate.detect_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return estimate;
  }

 private:
  // None -> no_tag; (None, reason[, detail]) -> that reason; a pose -> the measurement.
  cam::PoseResult Result(const py::object& result, const cosim::CapturedFrame& frame) const {
    if (result.is_none())
      return MakeUnavailable(frame, cam::UnavailableReason::kNoTag, "the estimator returned None");
    if (py::isinstance<py::tuple>(result)) {
      const py::tuple t = result.cast<py::tuple>();
      if (t.size() >= 2 && t.size() <= 3 && t[0].is_none()) return Unavailable(t, frame);
    }
    cam::ObjectPoseMeasurement m;
    m.t_capture_us = frame.t_capture_us;
    m.X_CO = PoseFromPython(result, name_.c_str());
    m.X_WO = frame.X_WC * m.X_CO;
    return m;
  }

  cam::Unavailable Unavailable(const py::tuple& t, const cosim::CapturedFrame& frame) const {
    const std::string name = t[1].cast<std::string>();
    const std::optional<cam::UnavailableReason> reason = ParseEnum<cam::UnavailableReason>(name);
    if (!reason)
      RaiseInCallback(name_, PyExc_ValueError,
                      fmt::format("reason '{}' is not one of {}", name,
                                  EnumNameList<cam::UnavailableReason>()));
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
