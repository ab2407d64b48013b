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
std::string Assignment(const py::handle& key, const py::handle& value) {
  if (!py::isinstance<py::str>(key))
    throw py::type_error(
        fmt::format("load_scenario(overrides): a key of the dict must be a str 'a.b.c'; got {}",
                    Describe(key)));
  const std::string name = key.cast<std::string>();
  if (py::isinstance<py::str>(value)) return name + "=" + value.cast<std::string>();
  const py::cpp_function to_list([](const py::object& o) { return o.attr("tolist")(); });
  try {
    const py::object json =
        py::module_::import("json").attr("dumps")(value, py::arg("default") = to_list);
    return name + "=" + json.cast<std::string>();
  } catch (py::error_already_set& e) {
    throw py::type_error(fmt::format(
        "load_scenario(overrides): the value of '{}' must be a str, number, bool, list or dict "
        "(numpy values through their tolist()); got {} ({})",
        name, Describe(value), e.what()));
  }
}

// A dict {key: value}, or a list or tuple of "key=value" strings (as --set); a bare string is
// refused (it would be read character by character).
std::vector<std::string> OverrideList(const py::object& overrides) {
  std::vector<std::string> list;
  if (overrides.is_none()) return list;
  if (py::isinstance<py::dict>(overrides)) {
    for (const auto& [key, value] : overrides.cast<py::dict>())
      list.push_back(Assignment(key, value));
    return list;
  }
  if (!py::isinstance<py::list>(overrides) && !py::isinstance<py::tuple>(overrides))
    throw py::type_error(fmt::format(
        "load_scenario(overrides) must be a dict {{'a.b': value}} or a list of 'a.b=value' "
        "strings{}; got {}",
        py::isinstance<py::str>(overrides) ? " (one override: put it in a list, ['a.b=value'])"
                                           : "",
        Describe(overrides)));
  for (const py::handle& item : overrides) {
    if (!py::isinstance<py::str>(item))
      throw py::type_error(fmt::format(
          "load_scenario(overrides): each item of the list must be a str 'a.b=value'; got {}",
          Describe(item)));
    list.push_back(item.cast<std::string>());
  }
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
      [](const py::object& file, const py::object& overrides) {
        const std::string path = PathFromPython(file, "load_scenario(file)");
        ScenarioHandle s;
        s.overrides = OverrideList(overrides);
        std::vector<vfg::ConfigOverride> given;
        for (const std::string& o : s.overrides) given.push_back({o, "load_scenario(overrides)"});
        s.scenario = cosim::LoadScenario(path, given);
        return s;
      },
      py::arg("file"), py::arg("overrides") = py::none(),
      "Loads and validates a scenario file (a str or os.PathLike), as `vfgrasp run` does. "
      "overrides: {'key.path': value} or a list/tuple ['key.path=value', ...] (as --set; a bare "
      "str is refused). Raises vfgrasp.ConfigError (a ValueError) naming "
      "the file, line and key.");
}

}  // namespace vfg::python
