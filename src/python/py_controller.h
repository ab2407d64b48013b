#pragma once
// A Python function as the loop's controller: my_fn(inp) -> 18 torques, or (torques, mode).

#include "control/controller_registry.h"
#include "python_module.h"

namespace vfg::python {

/// The registry entry of a controller that calls `fn` at every control update, reading the pose
/// from `source`. Its name is "python:" + fn.__name__.
control::ControllerEntry PythonControllerEntry(py::object fn, control::PoseSource source);

}  // namespace vfg::python
