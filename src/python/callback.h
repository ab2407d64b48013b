#pragma once
// Python callables called from the loop: the GIL is taken for the call, and a Python exception
// travels through the C++ loop as a CallbackError that the binding turns back into the
// original exception (with its traceback) after ending the episode with status `error`.

#include <memory>
#include <stdexcept>
#include <string>

#include "python_module.h"

namespace vfg::python {

/// A Python exception raised inside a callback, on its way out of the C++ loop.
class CallbackError : public std::runtime_error {
 public:
  CallbackError(const std::string& where, py::error_already_set error)
      : std::runtime_error(where + " raised " + error.what()), error_(std::move(error)) {}
  const py::error_already_set& error() const { return error_; }

 private:
  py::error_already_set error_;
};

/// A Python exception thrown from C++ inside a callback (py::type_error, py::value_error: a bad
/// return value), as a CallbackError; the GIL must be held.
inline CallbackError AsCallbackError(const std::string& where, const py::builtin_exception& e) {
  e.set_error();
  return CallbackError(where, py::error_already_set());
}

/// "python:" + the callable's __name__ (its type's name for an object with __call__): the name
/// of a Python plug-in in summaries.
inline std::string PluginName(const py::handle& fn) {
  const py::object name = py::getattr(fn, "__name__", py::type::of(fn).attr("__name__"));
  return "python:" + py::str(name).cast<std::string>();
}

/// A Python callable that may be copied and destroyed without the GIL (entries of the
/// controller and estimator registries are copied by the loop).
class SharedCallable {
 public:
  explicit SharedCallable(py::object fn)
      : fn_(new py::object(std::move(fn)), [](py::object* p) {
          py::gil_scoped_acquire gil;
          delete p;
        }) {}
  const py::object& get() const { return *fn_; }

 private:
  std::shared_ptr<py::object> fn_;
};

}  // namespace vfg::python
