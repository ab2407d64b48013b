#pragma once
// A Python function as the loop's estimator: my_est(frame, camera) -> X_CO (4 x 4, or (R, t)),
// None, or (None, reason[, detail]).

#include "cosim/estimator.h"
#include "python_module.h"

namespace vfg::python {

/// The registry entry of an estimator that calls `fn` on every completed capture. Its name is
/// "python:" + fn.__name__.
cosim::EstimatorEntry PythonEstimatorEntry(py::object fn);

}  // namespace vfg::python
