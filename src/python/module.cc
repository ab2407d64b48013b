// `import vfgrasp`: the module's entry point (what each part binds: python_module.h).

#include "python_module.h"

PYBIND11_MODULE(vfgrasp, m) {
  m.doc() =
      "vfgrasp: vision-in-the-loop grasping simulation (Bullet physics, OSMesa camera, AprilTag "
      "pose) with the paper's controller, as a Python module. load_scenario() reads a scenario "
      "file; run() runs it; Episode steps it; controller= and estimator= put Python code in the "
      "loop.";
  vfg::python::BindScenario(m);
  vfg::python::BindFrame(m);
  vfg::python::BindController(m);
  vfg::python::BindEstimator(m);
  vfg::python::BindEpisode(m);
}
