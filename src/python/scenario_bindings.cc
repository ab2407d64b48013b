// vfgrasp.load_scenario, vfgrasp.Scenario and the module's exceptions.

#include <fmt/format.h>

#include "core/error.h"
#include "cosim/scenario.h"
#include "cosim/summary_json.h"
#include "python_module.h"
#include "scenario_handle.h"

namespace vfg::python {
namespace {

// "key=value" for one override; the value as YAML: strings as given, everything else as JSON
// (YAML's flow style), numpy arrays and scalars through their tolist().
std::string Assignment(const std::string& key, const py::handle& value) {
  if (py::isinstance<py::str>(value)) return key + "=" + value.cast<std::string>();
  const py::cpp_function to_list([](const py::object& o) { return o.attr("tolist")(); });
  const py::object json =
      py::module_::import("json").attr("dumps")(value, py::arg("default") = to_list);
  return key + "=" + json.cast<std::string>();
}

std::vector<std::string> OverrideList(const py::object& overrides) {
  std::vector<std::string> list;
  if (overrides.is_none()) return list;
  if (py::isinstance<py::dict>(overrides)) {
    for (const auto& [key, value] : overrides.cast<py::dict>())
      list.push_back(Assignment(py::str(key).cast<std::string>(), value));
    return list;
  }
  for (const py::handle& item : overrides.cast<py::list>())
    list.push_back(item.cast<std::string>());
  return list;
}

// vfgrasp.Error (RuntimeError) and vfgrasp.ConfigError (Error and ValueError, with file, line,
// key and reason).
void BindExceptions(py::module_& m) {
  static PyObject* error = PyErr_NewExceptionWithDoc(
      "vfgrasp.Error", "A vfgrasp error (missing asset, invalid state, ...).", PyExc_RuntimeError,
      nullptr);
  static PyObject* config_error = PyErr_NewExceptionWithDoc(
      "vfgrasp.ConfigError",
      "Bad input in a scenario or config file: .file, .line, .key and .reason say where and why.",
      py::make_tuple(py::handle(error), py::handle(PyExc_ValueError)).release().ptr(), nullptr);
  m.attr("Error") = py::handle(error);
  m.attr("ConfigError") = py::handle(config_error);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const vfg::ConfigError& e) {
      py::object instance = py::reinterpret_borrow<py::object>(config_error)(e.what());
      instance.attr("file") = e.file();
      instance.attr("line") = e.line();
      instance.attr("key") = e.key();
      instance.attr("reason") = e.reason();
      PyErr_SetObject(config_error, instance.ptr());
    } catch (const vfg::Error& e) {
      PyErr_SetString(error, e.what());
    }
  });
}

}  // namespace

void BindScenario(py::module_& m) {
  BindExceptions(m);
  py::class_<ScenarioHandle>(m, "Scenario",
                             "A validated scenario (load_scenario). Immutable; load again with "
                             "other overrides to change it.")
      .def_property_readonly("name", [](const ScenarioHandle& s) { return s.scenario.name; })
      .def_property_readonly("file",
                             [](const ScenarioHandle& s) { return s.scenario.file.string(); })
      .def_property_readonly("duration_s",
                             [](const ScenarioHandle& s) { return s.scenario.duration_s; })
      .def_property_readonly("has_camera",
                             [](const ScenarioHandle& s) { return s.scenario.has_camera(); })
      .def_property_readonly("controller",
                             [](const ScenarioHandle& s) { return s.scenario.controller.variant; })
      .def_readonly("overrides", &ScenarioHandle::overrides, "the overrides applied (key=value)")
      .def(
          "to_dict",
          [](const ScenarioHandle& s) { return JsonToPython(cosim::ScenarioToJson(s.scenario)); },
          "every field, as manifest.json echoes it")
      .def("__repr__", [](const ScenarioHandle& s) {
        return fmt::format("<vfgrasp.Scenario '{}' from {}>", s.scenario.name,
                           s.scenario.file.string());
      });
  m.def(
      "load_scenario",
      [](const std::string& file, const py::object& overrides) {
        ScenarioHandle s;
        s.overrides = OverrideList(overrides);
        std::vector<vfg::ConfigOverride> given;
        for (const std::string& o : s.overrides) given.push_back({o, "load_scenario(overrides)"});
        s.scenario = cosim::LoadScenario(file, given);
        return s;
      },
      py::arg("file"), py::arg("overrides") = py::none(),
      "Loads and validates a scenario file, as `vfgrasp run` does. overrides: {'key.path': value} "
      "or ['key.path=value', ...] (as --set). Raises vfgrasp.ConfigError (a ValueError) naming "
      "the file, line and key.");
}

}  // namespace vfg::python
