// vfgrasp.Episode (a steppable run), vfgrasp.run and vfgrasp.render.

#include <fmt/format.h>

#include <cmath>

#include "callback.h"
#include "cosim/camera_view.h"
#include "cosim/episode.h"
#include "cosim/summary_json.h"
#include "frame.h"
#include "py_controller.h"
#include "py_estimator.h"
#include "python_module.h"
#include "run/run_scenario.h"
#include "scenario_handle.h"

namespace vfg::python {
namespace {

// A callback argument: None or a callable; throws py::type_error naming `what` otherwise.
void RequireCallable(const py::object& fn, const char* what, const char* signature) {
  if (!fn.is_none() && !PyCallable_Check(fn.ptr()))
    throw py::type_error(
        fmt::format("{} must be a callable {} (or None); got {}", what, signature, Describe(fn)));
}

// The plug-ins of a run: Python functions in place of the scenario's controller / estimator.
cosim::EpisodePlugins Plugins(const cosim::Scenario& sc, const py::object& controller,
                              const py::object& estimator, const py::object& pose_source) {
  RequireCallable(controller, "controller", "f(vfgrasp.ControlInput) -> torques");
  RequireCallable(estimator, "estimator", "f(vfgrasp.Frame, vfgrasp.Camera) -> X_CO");
  cosim::EpisodePlugins plugins;
  if (!pose_source.is_none() && controller.is_none())
    throw py::value_error(
        "pose_source says where a Python controller's pose comes from: pass "
        "controller= too (or leave pose_source out)");
  if (!controller.is_none()) {
    control::PoseSource source = control::FindController(sc.controller.variant)->pose_source;
    if (!pose_source.is_none()) {
      const std::string names = EnumNameList<control::PoseSource>();
      if (!py::isinstance<py::str>(pose_source))
        throw py::type_error(
            fmt::format("pose_source must be one of {}; got {}", names, Describe(pose_source)));
      const std::string name = pose_source.cast<std::string>();
      const std::optional<control::PoseSource> parsed = ParseEnum<control::PoseSource>(name);
      if (!parsed)
        throw py::value_error(fmt::format("pose_source must be one of {}, got '{}'", names, name));
      source = *parsed;
    }
    plugins.controller = PythonControllerEntry(controller, source);
  }
  if (!estimator.is_none()) {
    if (sc.estimating_cameras().empty())
      throw vfg::Error(sc.file.string() +
                       ": an estimator needs an estimating camera, the scenario has none");
    plugins.estimator = PythonEstimatorEntry(estimator);
  }
  return plugins;
}

// Runs f without the GIL; a Python exception from a callback is re-raised (after on_error).
template <class F, class E>
auto WithoutGil(F&& f, E&& on_error) -> decltype(f()) {
  std::optional<py::error_already_set> raised;
  std::string detail;
  try {
    py::gil_scoped_release release;
    return f();
  } catch (const CallbackError& e) {
    raised = e.error();
    detail = e.what();
  }
  on_error(detail);
  throw *raised;
}

py::dict RunResult(const cosim::EpisodeSummary& summary, const cosim::Trace& trace) {
  py::dict result;
  result["summary"] = JsonToPython(cosim::SummaryToJson(summary));
  result["trace"] = TraceToDict(trace);
  return result;
}

py::dict ContactDict(const sim::ContactState& c) {
  py::dict d;
  d["in_contact"] = c.in_contact;
  d["dr"] = c.dr;
  d["normal_force"] = c.normal_force;
  d["tangential_force"] = c.tangential_force_W;
  d["point"] = c.point_W;
  d["normal"] = c.normal_W;
  return d;
}

class PyEpisode {
 public:
  PyEpisode(const ScenarioHandle& sc, const py::object& controller, const py::object& estimator,
            const py::object& pose_source, bool depth_and_mask, bool regions)
      : episode_(sc.scenario, Plugins(sc.scenario, controller, estimator, pose_source)),
        depth_and_mask_(depth_and_mask),
        regions_(regions) {
    Reset();
  }

  void Reset() {
    const Stepping stepping(this, "reset()");
    trace_ = std::make_unique<cosim::Trace>(cosim::Episode::TraceColumns(episode_.scenario()));
    cosim::EpisodeOutputs outputs;
    outputs.trace = trace_.get();
    outputs.depth_and_mask = depth_and_mask_;
    outputs.whole_images = !regions_;
    episode_.Reset(outputs);
  }
  bool Step() {
    const Stepping stepping(this, "step()");
    return WithoutGil([&] { return episode_.Step(); }, Abort());
  }
  bool StepUntil(double t) {
    const Stepping stepping(this, "step_until()");
    if (!std::isfinite(t))
      throw py::value_error(fmt::format("step_until(t): t must be a finite time [s]; got {}", t));
    return WithoutGil([&] { return episode_.StepUntil(t); }, Abort());
  }
  py::dict Run() {
    const Stepping stepping(this, "run()");
    WithoutGil(
        [&] {
          while (episode_.Step()) {
          }
          return true;
        },
        Abort());
    return RunResult(episode_.summary(), *trace_);
  }

  const cosim::Episode& episode() const { return episode_; }
  const cosim::Trace& trace() const { return *trace_; }

  py::object Measurement() const {
    const std::optional<cosim::CameraMeasurement>& m = episode_.last_measurement();
    if (!m || !m->valid) return py::none();
    py::dict d = PoseToDict(m->X_WO);
    d["frame"] = m->frame;
    d["t_capture"] = UsToSeconds(m->t_capture_us);
    d["t_release"] = UsToSeconds(m->t_release_us);
    d["tag_ids"] = m->tag_ids;
    return d;
  }
  py::object MeasurementReason() const {
    const std::optional<cosim::CameraMeasurement>& m = episode_.last_measurement();
    if (!m) return py::str("no_measurement_yet");
    if (m->valid) return py::none();
    return py::str(EnumName(m->reason));
  }

 private:
  // Marks the episode busy for one call of `method` (the GIL is held when it is checked and
  // set); a call while busy comes from one of the episode's own callbacks (controller,
  // estimator), which would re-enter the loop mid-step, or from another thread: refused.
  class Stepping {
   public:
    Stepping(PyEpisode* e, const char* method) : e_(e) {
      if (e_->busy_)
        throw vfg::Error(fmt::format(
            "Episode.{} called while the episode is inside {}: from one of its own callbacks "
            "(controller, estimator) or from another thread; an episode cannot be stepped or "
            "reset from inside its own loop (return from the callback first)",
            method, e_->busy_));
      e_->busy_ = method;
    }
    ~Stepping() { e_->busy_ = nullptr; }
    Stepping(const Stepping&) = delete;
    Stepping& operator=(const Stepping&) = delete;

   private:
    PyEpisode* e_;
  };

  std::function<void(const std::string&)> Abort() {
    return [this](const std::string& detail) { episode_.Abort(detail); };
  }

  cosim::Episode episode_;
  bool depth_and_mask_ = false;
  bool regions_ = false;
  const char* busy_ = nullptr;  // the method running now ("step()", ...), or null
  std::unique_ptr<cosim::Trace> trace_;
};

py::dict Render(const ScenarioHandle& sc, double t) {
  const cosim::Scenario& scenario = sc.scenario;
  if (!scenario.has_camera())
    throw vfg::Error(scenario.file.string() + ": the scenario has no camera");
  if (!(t >= 0.0 && t <= scenario.duration_s))
    throw py::value_error(fmt::format("t = {} is outside [0, {}] s", t, scenario.duration_s));
  cosim::Episode episode(scenario);
  cosim::RenderedView view;
  {
    py::gil_scoped_release release;
    cam::Renderer renderer(scenario.main_camera().camera);
    episode.Reset();
    episode.StepUntil(t);
    view = cosim::RenderEpisodeView(episode, renderer);
  }
  auto images = std::make_shared<Frame>();
  images->bgr = view.frame.rgb;
  images->depth = view.frame.depth;
  images->mask = view.frame.mask;
  images->t_capture_s = view.t_s;
  images->X_WC = view.X_WC;
  const py::object owner = py::cast(images);
  py::dict r;
  r["t"] = view.t_s;
  r["rgb"] = RgbView(images->bgr, owner);
  r["bgr"] = ImageView(images->bgr, owner);
  r["depth"] = ImageView(images->depth, owner);
  r["mask"] = ImageView(images->mask, owner);
  r["X_WC"] = Eigen::Matrix4d(view.X_WC.matrix());
  r["X_WO"] = Eigen::Matrix4d(view.X_WO.matrix());
  r["X_CO"] = Eigen::Matrix4d(view.X_CO.matrix());
  nlohmann::json tags = nlohmann::json::array();
  for (const cam::TagVisibility& v : view.tags) tags.push_back(cosim::TagVisibilityJson(v));
  r["tags"] = JsonToPython(tags);
  return r;
}

py::dict Run(const ScenarioHandle& sc, const py::object& out, const py::object& controller,
             const py::object& estimator, const py::object& pose_source, bool video, bool force) {
  cosim::EpisodePlugins plugins = Plugins(sc.scenario, controller, estimator, pose_source);
  const auto ignore = [](const std::string&) {};
  if (out.is_none()) {
    cosim::Episode episode(sc.scenario, std::move(plugins));
    cosim::Trace trace(cosim::Episode::TraceColumns(sc.scenario));
    cosim::EpisodeOutputs outputs;
    outputs.trace = &trace;
    const cosim::EpisodeSummary summary = WithoutGil([&] { return episode.Run(outputs); }, ignore);
    return RunResult(summary, trace);
  }
  const std::string dir = PathFromPython(out, "run(out)");
  run::RunWriteOptions options;
  options.progress = false;
  options.no_video = !video;
  options.force = force;
  options.overrides = sc.overrides;
  const run::ScenarioRun written = WithoutGil(
      [&] { return run::RunScenarioInto(sc.scenario, dir, options, std::move(plugins)); }, ignore);
  return RunResult(written.summary, written.trace);
}

}  // namespace

void BindEpisode(py::module_& m) {
  py::class_<PyEpisode>(m, "Episode",
                        "A run you can step: physics, camera, estimator and controller in one "
                        "loop. Starts reset (t = 0).")
      .def(py::init<const ScenarioHandle&, const py::object&, const py::object&, const py::object&,
                    bool, bool>(),
           py::arg("scenario"), py::arg("controller") = py::none(),
           py::arg("estimator") = py::none(), py::arg("pose_source") = py::none(),
           py::arg("depth_and_mask") = false, py::arg("regions") = false,
           "controller: f(vfgrasp.ControlInput) -> 18 finite torques or (torques, mode), called "
           "at the controller's rate; estimator: f(vfgrasp.Frame, vfgrasp.Camera) -> X_CO (a 4x4 "
           "rigid transform, bottom row 0 0 0 1, or (R, t)), None, or (None, reason[, detail]), "
           "called at every capture (any other return value raises TypeError / ValueError "
           "saying what was expected); pose_source ('estimator' | 'truth'): where a Python "
           "controller's pose comes from (default: as the scenario's controller); "
           "depth_and_mask: render them for every frame; regions: capture only the regions of "
           "interest (estimation.roi) as `vfgrasp run` does -- faster, but ep.frame is then a "
           "crop (frame.region says where); default False: whole camera images (the trace is "
           "the same either way). The callbacks may read the episode but not step or reset it.")
      .def("reset", &PyEpisode::Reset, "back to t = 0 (a new trace)")
      .def("step", &PyEpisode::Step, "one physics step; False once the run has ended")
      .def("step_until", &PyEpisode::StepUntil, py::arg("t"),
           "steps until time t [s] or the end; False once the run has ended")
      .def("run", &PyEpisode::Run, "steps to the end; {'summary': dict, 'trace': {column: array}}")
      .def_property_readonly("t", [](const PyEpisode& e) { return e.episode().time_s(); })
      .def_property_readonly("q", [](const PyEpisode& e) { return e.episode().q(); })
      .def_property_readonly("qd", [](const PyEpisode& e) { return e.episode().qd(); })
      .def_property_readonly(
          "object_pose",
          [](const PyEpisode& e) { return PoseToDict(e.episode().object_state().X_WO); },
          "the true object pose {position, rotation}")
      .def_property_readonly(
          "fingertips",
          [](const PyEpisode& e) {
            py::list tips;
            for (const sim::ContactState& c : e.episode().contacts()) tips.append(ContactDict(c));
            return tips;
          },
          "per fingertip: in_contact, dr [m], normal_force [N], tangential_force, point, normal")
      .def_property_readonly(
          "frame",
          [](const PyEpisode& e) -> py::object {
            const cosim::CapturedFrame* f = e.episode().last_frame();
            if (!f) return py::none();
            return py::cast(std::make_shared<Frame>(CopiedFrame(*f)));
          },
          "the last camera frame (a copy), or None; the whole camera image unless the episode "
          "was made with regions=True")
      .def_property_readonly("measurement", &PyEpisode::Measurement,
                             "the newest released pose {position, rotation, frame, t_capture, "
                             "t_release, tag_ids} (world frame), or None when it is invalid")
      .def_property_readonly("measurement_reason", &PyEpisode::MeasurementReason,
                             "why the newest measurement is invalid (None when valid)")
      .def_property_readonly(
          "availability",
          [](const PyEpisode& e) { return EnumName(e.episode().availability().state); },
          "whether the controller had a pose at the last update, or why not: 'available', "
          "'no_measurement_yet', 'stale', 'recovering', 'invalid_measurement' (the newest "
          "measurement is invalid: measurement_reason says why)")
      .def_property_readonly(
          "mode", [](const PyEpisode& e) { return EnumName(e.episode().controller_state().mode); })
      .def_property_readonly(
          "torques", [](const PyEpisode& e) { return e.episode().control_output().torques.u; },
          "the torques of the last control update")
      .def_property_readonly("done", [](const PyEpisode& e) { return e.episode().done(); })
      .def_property_readonly(
          "status", [](const PyEpisode& e) { return EnumName(e.episode().summary().status); })
      .def_property_readonly("summary",
                             [](const PyEpisode& e) {
                               return JsonToPython(cosim::SummaryToJson(e.episode().summary()));
                             })
      .def_property_readonly(
          "trace", [](const PyEpisode& e) { return TraceToDict(e.trace()); },
          "{column: array} of the rows so far");
  m.def("run", &Run, py::arg("scenario"), py::arg("out") = py::none(),
        py::arg("controller") = py::none(), py::arg("estimator") = py::none(),
        py::arg("pose_source") = py::none(), py::arg("video") = true, py::arg("force") = false,
        "Runs a scenario to the end: {'summary': dict, 'trace': {column: array}}. out: a folder "
        "(a str or os.PathLike) to write as `vfgrasp run --out` does (None: nothing written). "
        "controller, estimator, pose_source: as for Episode.");
  m.def("render", &Render, py::arg("scenario"), py::arg("t"),
        "The camera's view at time t as `vfgrasp render` writes it: rgb/bgr/depth/mask arrays, "
        "X_WC, X_WO, X_CO (4x4) and each tag's visibility.");
  m.attr("TRACE_COLUMNS") = cosim::TraceColumnNames();  // one camera (a rig adds cam_* columns)
}

}  // namespace vfg::python
