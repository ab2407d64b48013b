#include "py_controller.h"

#include <fmt/format.h>

#include <limits>

#include "callback.h"
#include "control/virtual_frame.h"

namespace vfg::python {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// What a Python controller sees at one update (vfgrasp.ControlInput); copies, so that the
/// function may keep it.
struct PyControlInput {
  double t = 0.0;
  Eigen::VectorXd q, qd;
  RowMatrix tip_positions;  // N x 3
  std::vector<Eigen::Matrix3d> tip_rotations;
  std::vector<model::Matrix3X> J_tip, J_omega;
  std::optional<control::PoseMeasurement> measurement;
  Eigen::Vector3d x_d, x_c;
  Eigen::Matrix3d R_d, R_vir;
  control::GainValues gains;
  Eigen::VectorXd damping;
  std::vector<double> radii;
  std::string virtual_frame, mode;
  bool what_if = false;
};

// A stack of equally sized matrices as one (count, rows, cols) array.
template <class M>
py::array_t<double> Stack(const std::vector<M>& mats) {
  const auto n = static_cast<py::ssize_t>(mats.size());
  const py::ssize_t rows = mats.empty() ? 0 : mats[0].rows(),
                    cols = mats.empty() ? 0 : mats[0].cols();
  py::array_t<double> a({n, rows, cols});
  auto out = a.mutable_unchecked<3>();
  for (py::ssize_t k = 0; k < n; ++k)
    for (py::ssize_t r = 0; r < rows; ++r)
      for (py::ssize_t c = 0; c < cols; ++c) out(k, r, c) = mats[static_cast<std::size_t>(k)](r, c);
  return a;
}

class PythonController final : public control::Controller {
 public:
  PythonController(SharedCallable fn, std::string name, const control::ControllerContext& context)
      : fn_(std::move(fn)), name_(std::move(name)), context_(context) {}

  control::ControlOutput Compute(const control::ControlInput& in,
                                 control::ControllerState* state) const override {
    const control::ControlMode previous = state->mode;
    LatchAnchor(in, state);
    control::ControlOutput out;
    const control::VirtualFrameAnchor anchor =
        state->anchor.R_tip.empty() ? control::AnchorVirtualFrame(in.kin) : state->anchor;
    out.R_vir = control::VirtualAttitude(context_.virtual_frame, in.kin, anchor);
    out.torques.x_c = control::FingertipCentroid(in.kin);
    control::ControlMode mode = in.measurement ? control::ControlMode::kObject
                                : state->last  ? control::ControlMode::kVirtualFrame
                                               : control::ControlMode::kGraspOnly;
    out.torques.u = Call(in, previous, out, &mode);
    const auto n = out.torques.u.size();
    // The parts are the function's own business: unknown (NaN in the trace).
    out.torques.u_s = out.torques.u_p = out.torques.u_o =
        Eigen::VectorXd::Constant(n, std::numeric_limits<double>::quiet_NaN());
    state->mode = out.mode = mode;
    if (control::IsObjectVirtualSwitch(previous, mode)) ++state->switches;
    out.switched = mode != previous;
    out.target.position = in.measurement ? in.measurement->x : out.torques.x_c;
    out.target.attitude = in.measurement ? in.measurement->R : out.R_vir;
    out.target.goal_position = context_.x_d;
    out.target.goal_attitude = context_.R_d;
    return out;
  }

 private:
  // The virtual frame is anchored at the first update without a pose after one with it (as the
  // paper's controller does), and released when the pose returns.
  void LatchAnchor(const control::ControlInput& in, control::ControllerState* state) const {
    if (in.measurement) {
      state->last = *in.measurement;
      state->anchor.R_tip.clear();
    } else if (state->last && state->anchor.R_tip.empty()) {
      state->anchor = control::AnchorAtLoss(context_.virtual_frame, in.kin, state->last->R);
    }
  }

  PyControlInput Input(const control::ControlInput& in, control::ControlMode previous,
                       const control::ControlOutput& out) const {
    PyControlInput p;
    p.t = in.t_s;
    p.q = in.q;
    p.qd = in.qd;
    const std::size_t tips = in.kin.X_WT.size();
    p.tip_positions.resize(static_cast<Eigen::Index>(tips), 3);
    for (std::size_t i = 0; i < tips; ++i) {
      p.tip_positions.row(static_cast<Eigen::Index>(i)) = in.kin.X_WT[i].translation().transpose();
      p.tip_rotations.push_back(in.kin.X_WT[i].linear());
    }
    p.J_tip = in.kin.J_tip;
    p.J_omega = in.kin.J_omega;
    p.measurement = in.measurement;
    p.x_d = context_.x_d;
    p.R_d = context_.R_d;
    p.x_c = out.torques.x_c;
    p.R_vir = out.R_vir;
    p.gains = context_.gains;
    p.damping = context_.gains.damping;
    p.radii = context_.gains.radii;
    p.virtual_frame = EnumName(context_.virtual_frame);
    p.mode = EnumName(previous);
    p.what_if = in.what_if;
    return p;
  }

  // Calls the function; its torques, and its mode if it returned one.
  Eigen::VectorXd Call(const control::ControlInput& in, control::ControlMode previous,
                       const control::ControlOutput& out, control::ControlMode* mode) const {
    py::gil_scoped_acquire gil;
    try {
      return Returned(fn_.get()(Input(in, previous, out)), in.q.size(), mode);
    } catch (py::error_already_set& e) {
      throw CallbackError(name_, std::move(e));
    } catch (const py::builtin_exception& e) {
      throw AsCallbackError(name_, e);
    }
  }

  // The torques (and mode) of a return value: n finite numbers, or a pair (torques, mode name);
  // throws py::type_error / py::value_error saying what was expected.
  Eigen::VectorXd Returned(const py::object& result, Eigen::Index n,
                           control::ControlMode* mode) const {
    const std::string who = "controller " + name_;
    const std::string torques_expected = fmt::format(
        "{} finite torques [N m]: a sequence or numpy array of shape ({},) of numbers", n, n);
    py::object torques = result;
    if (py::isinstance<py::tuple>(result) && py::len(result) == 2) {
      const py::tuple pair = result.cast<py::tuple>();
      torques = pair[0];
      const std::string modes = EnumNameList<control::ControlMode>();
      if (!py::isinstance<py::str>(pair[1]))
        throw py::type_error(
            fmt::format("{}: the mode of (torques, mode) must be one of {}; got {}", who, modes,
                        Describe(pair[1])));
      const std::string name = pair[1].cast<std::string>();
      const std::optional<control::ControlMode> parsed = ParseEnum<control::ControlMode>(name);
      if (!parsed)
        throw py::value_error(fmt::format("{}: mode '{}' is not one of {}", who, name, modes));
      *mode = *parsed;
    }
    const Numbers u =
        NumberArray(torques, {static_cast<py::ssize_t>(n)},
                    who + ": the return value (torques, or (torques, mode))", torques_expected);
    return Eigen::Map<const Eigen::VectorXd>(u.data(), n);
  }

  SharedCallable fn_;
  std::string name_;
  control::ControllerContext context_;
};

}  // namespace

control::ControllerEntry PythonControllerEntry(py::object fn, control::PoseSource source) {
  const std::string name = PluginName(fn);
  SharedCallable callable(std::move(fn));
  return {name, "a Python function", source, [callable, name](const control::ControllerContext& c) {
            return std::make_unique<PythonController>(callable, name, c);
          }};
}

// The gain named `key` of control::GainValues's field list.
double GainNamed(const control::GainValues& gains, const std::string& key) {
  struct Find {
    const std::string& key;
    double value = 0.0;
    void operator()(const char* name, const double& v, const FieldRule& = {}) {
      if (key == name) value = v;
    }
  } find{key};
  control::GainValues::Fields(gains, find);
  return find.value;
}

// Each gain of the control law as a read-only attribute named as in a scenario (f_d, K_p, ...).
void DefineGainAttributes(py::class_<PyControlInput>& input) {
  struct Define {
    py::class_<PyControlInput>& input;
    void operator()(const char* name, const double&, const FieldRule& = {}) {
      const std::string key = name;
      input.def_property_readonly(
          name, [key](const PyControlInput& p) { return GainNamed(p.gains, key); });
    }
  } define{input};
  const control::GainValues defaults;
  control::GainValues::Fields(defaults, define);
}

void BindController(py::module_& m) {
  py::class_<PyControlInput> input(m, "ControlInput",
                                   "What a controller sees at one control update (all world "
                                   "frame).");
  input.def_readonly("t", &PyControlInput::t, "simulated time [s]")
      .def_readonly("q", &PyControlInput::q, "joint angles (18) [rad]")
      .def_readonly("qd", &PyControlInput::qd, "joint velocities (18) [rad/s]")
      .def_readonly("tip_positions", &PyControlInput::tip_positions,
                    "fingertip centres x_0i (N x 3) [m]")
      .def_property_readonly(
          "tip_rotations", [](const PyControlInput& p) { return Stack(p.tip_rotations); },
          "fingertip attitudes R_0i (N x 3 x 3)")
      .def_property_readonly(
          "J_tip", [](const PyControlInput& p) { return Stack(p.J_tip); },
          "fingertip-centre Jacobians J_0i (N x 3 x 18)")
      .def_property_readonly(
          "J_omega", [](const PyControlInput& p) { return Stack(p.J_omega); },
          "fingertip angular-velocity Jacobians J_Oi (N x 3 x 18)")
      .def_property_readonly(
          "measurement",
          [](const PyControlInput& p) -> py::object {
            if (!p.measurement) return py::none();
            py::dict d;
            d["position"] = p.measurement->x;
            d["rotation"] = p.measurement->R;
            return d;
          },
          "the object's pose {position, rotation} when available, else None")
      .def_readonly("x_d", &PyControlInput::x_d, "goal position")
      .def_readonly("R_d", &PyControlInput::R_d, "goal attitude")
      .def_readonly("x_c", &PyControlInput::x_c, "fingertip centroid (eq. 13)")
      .def_readonly("R_vir", &PyControlInput::R_vir,
                    "the scenario's virtual frame attitude, anchored at the loss of the pose")
      .def_readonly("virtual_frame", &PyControlInput::virtual_frame,
                    "the scenario's virtual frame kind")
      .def_readonly("damping", &PyControlInput::damping, "diagonal of C (18)")
      .def_readonly("radii", &PyControlInput::radii, "fingertip radii r_i [m]")
      .def_readonly("mode", &PyControlInput::mode, "the mode of the previous update")
      .def_readonly("what_if", &PyControlInput::what_if,
                    "True for the loop's what-if call at a switch (on a copy of the state): do "
                    "not update your controller's memory");
  DefineGainAttributes(input);
}

}  // namespace vfg::python
