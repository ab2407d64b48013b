"""Misuse of the Python API: every case runs in a subprocess of its own, which must end by itself
(not by a signal: no input from Python crashes the interpreter) and raise a Python exception
whose type and message say what was expected. A few cases must simply not crash."""
import os
import re
import subprocess
import sys
import textwrap

import pytest

# The subprocess's prelude: the module, two scenarios (fig4 with a camera, paper_table2 without)
# and harmless callbacks. `case()` is the body; its exception is printed as "RAISED Type: text".
PRELUDE = """
import gc, math, os, pathlib, sys, tempfile
import numpy as np
import vfgrasp

ROOT = pathlib.Path(os.environ["VFGRASP_ROOT"])
def load(name, **overrides):
    return vfgrasp.load_scenario(str(ROOT / "experiments" / f"{name}.yaml"),
                                 overrides={"duration_s": 0.3, **overrides})
def zeros(inp):
    return np.zeros(18)
def truth(episode):
    # The estimator's answer: the true pose in the camera frame.
    def estimate(frame, camera):
        X = np.eye(4)
        X[:3, :3] = episode[0].object_pose["rotation"]
        X[:3, 3] = episode[0].object_pose["position"]
        return np.linalg.inv(frame.X_WC) @ X
    return estimate
def controller_returning(value):
    def f(inp):
        return value
    return f
def estimator_returning(value):
    def f(frame, camera):
        return value
    return f
def step(**kwargs):
    ep = vfgrasp.Episode(load(kwargs.pop("scenario", "fig4")), **kwargs)
    ep.step_until(0.2)
    return ep
"""
EPILOGUE = """
try:
    case()
except BaseException as e:
    print(f"RAISED {type(e).__name__}: {e}", flush=True)
    sys.exit(3)
print("NO EXCEPTION", flush=True)
"""

# (id, body of case(), expected exception type name or None for "must run without one",
#  regular expression the message must match).
CASES = [
    # ---- the cases ----
    ("no_camera_estimator_pose_source_episode",
     "vfgrasp.Episode(load('paper_table2'), controller=zeros, pose_source='estimator')",
     "ConfigError", r"paper_table2\.yaml: key 'controller': variant 'python:zeros' needs the pose "
                    r"from a camera: add a camera: section"),
    ("no_camera_estimator_pose_source_run",
     "vfgrasp.run(load('paper_table2'), controller=zeros, pose_source='estimator')",
     "ConfigError", r"needs the pose from a camera"),
    ("no_camera_estimator_pose_source_run_out",
     "out = pathlib.Path(tempfile.mkdtemp()) / 'run'\n"
     "try:\n"
     "    vfgrasp.run(load('paper_table2'), out=out, controller=zeros, pose_source='estimator')\n"
     "finally:\n"
     "    assert not out.exists(), 'a refused run wrote its folder'\n"
     "    out.parent.rmdir()",
     "ConfigError", r"needs the pose from a camera"),
    ("reset_inside_controller",
     "ep = []\n"
     "def f(inp):\n"
     "    ep[0].reset()\n"
     "    return np.zeros(18)\n"
     "ep.append(vfgrasp.Episode(load('paper_ground_truth'), controller=f))\n"
     "try:\n"
     "    ep[0].step()\n"
     "finally:\n"
     "    assert ep[0].status == 'error', ep[0].status",
     "Error", r"Episode\.reset\(\) called while the episode is inside step\(\): from one of its "
              r"own callbacks"),
    ("step_inside_controller",
     "ep = []\n"
     "def f(inp):\n"
     "    ep[0].step()\n"
     "    return np.zeros(18)\n"
     "ep.append(vfgrasp.Episode(load('paper_ground_truth'), controller=f))\n"
     "ep[0].step_until(0.1)",
     "Error", r"Episode\.step\(\) called while the episode is inside step_until\(\)"),
    ("run_inside_estimator",
     "ep = []\n"
     "def g(frame, camera):\n"
     "    ep[0].run()\n"
     "ep.append(vfgrasp.Episode(load('fig4'), estimator=g))\n"
     "ep[0].run()",
     "Error", r"Episode\.run\(\) called while the episode is inside run\(\)"),
    ("controller_returns_strings",
     "step(controller=controller_returning(['0'] * 18))",
     "TypeError", r"controller python:f: the return value .* must be 18 finite torques.*got a "
                  r"list of length 18 \(first item: the str '0'\).*dtype <U1, not numbers"),
    ("estimator_pose_bottom_row",
     "X = np.eye(4); X[3] = [1, 2, 3, 4]\n"
     "step(estimator=estimator_returning(X))",
     "ValueError", r"estimator python:f: the pose X_CO .* must be a rigid transform X_CO: a 4 x 4 "
                   r"matrix with bottom row 0 0 0 1.*got a bottom row \[1, 2, 3, 4\]"),
    # ---- controller return values ----
    ("controller_returns_none", "step(controller=controller_returning(None))",
     "TypeError", r"must be 18 finite torques .*; got None"),
    ("controller_returns_nan",
     "step(controller=controller_returning(np.full(18, np.nan)))",
     "ValueError", r"must be 18 finite torques .*\(nan at flat index 0\)"),
    ("controller_returns_17", "step(controller=controller_returning(np.zeros(17)))",
     "ValueError", r"shape \(17,\), expected \(18,\)"),
    ("controller_returns_a_row", "step(controller=controller_returning([[0.0] * 18]))",
     "ValueError", r"shape \(1, 18\), expected \(18,\)"),
    ("controller_returns_ragged", "step(controller=controller_returning([[0.0], 0.0] * 9))",
     "TypeError", r"must be 18 finite torques"),
    ("controller_returns_booleans", "step(controller=controller_returning([True] * 18))",
     "TypeError", r"dtype bool, not numbers"),
    ("controller_returns_a_string", "step(controller=controller_returning('0' * 18))",
     "TypeError", r"must be 18 finite torques .*; got the str '000"),
    ("controller_mode_not_a_string", "step(controller=controller_returning((np.zeros(18), 3)))",
     "TypeError", r"the mode of \(torques, mode\) must be one of object \| .*; got an int 3"),
    ("controller_raises_keyboard_interrupt",
     "def f(inp):\n"
     "    raise KeyboardInterrupt('stop')\n"
     "step(controller=f)",
     "KeyboardInterrupt", r"stop"),
    # ---- estimator return values ----
    ("estimator_pose_not_orthonormal",
     "step(estimator=estimator_returning(np.diag([2.0, 1.0, 1.0, 1.0])))",
     "ValueError", r"the rotation must be orthonormal .*with det R = \+1; got \|R\^T R - I\| = "),
    ("estimator_pose_reflection",
     "step(estimator=estimator_returning(np.diag([-1.0, 1.0, 1.0, 1.0])))",
     "ValueError", r"det R = -1"),
    ("estimator_pose_nan",
     "X = np.eye(4); X[0, 3] = np.nan\n"
     "step(estimator=estimator_returning(X))",
     "ValueError", r"rigid transform X_CO.*nan at flat index 3"),
    ("estimator_returns_a_string", "step(estimator=estimator_returning('eye'))",
     "TypeError", r"must be a rigid transform X_CO.*got the str 'eye'"),
    ("estimator_returns_a_dict", "step(estimator=estimator_returning({'R': np.eye(3)}))",
     "TypeError", r"must be a rigid transform X_CO.*got a dict"),
    ("estimator_pair_short_t",
     "step(estimator=estimator_returning((np.eye(3), [0.0, 0.0])))",
     "ValueError", r"t of \(R, t\) must be 3 finite numbers; got .*shape \(2,\), expected \(3,\)"),
    ("estimator_reason_not_a_string", "step(estimator=estimator_returning((None, 5)))",
     "TypeError", r"the reason of \(None, reason\) must be one of .*no_tag.*; got an int 5"),
    ("estimator_reason_missing", "step(estimator=estimator_returning((None,)))",
     "ValueError", r"must be \(None, reason\) or \(None, reason, detail\); got a tuple of length 1"),
    # ---- arguments ----
    ("controller_not_callable", "vfgrasp.Episode(load('fig4'), controller=5)",
     "TypeError", r"controller must be a callable f\(vfgrasp\.ControlInput\) -> torques \(or "
                  r"None\); got an int 5"),
    ("estimator_not_callable", "vfgrasp.run(load('fig4'), estimator='apriltag')",
     "TypeError", r"estimator must be a callable .*; got the str 'apriltag'"),
    ("estimator_without_camera",
     "vfgrasp.Episode(load('paper_table2'), estimator=estimator_returning(None))",
     "Error", r"an estimator needs an estimating camera"),
    ("pose_source_not_a_string",
     "vfgrasp.Episode(load('fig4'), controller=zeros, pose_source=1)",
     "TypeError", r"pose_source must be one of estimator \| truth; got an int 1"),
    ("pose_source_without_controller", "vfgrasp.Episode(load('fig4'), pose_source='truth')",
     "ValueError", r"pass controller= too"),
    ("episode_of_none", "vfgrasp.Episode(None)", "TypeError", r"scenario: vfgrasp\.Scenario"),
    ("episode_of_a_path", "vfgrasp.Episode(str(ROOT / 'experiments' / 'fig4.yaml'))",
     "TypeError", r"scenario: vfgrasp\.Scenario"),
    ("depth_and_mask_a_string", "vfgrasp.Episode(load('fig4'), depth_and_mask='yes')",
     "TypeError", r"depth_and_mask: bool"),
    ("step_until_nan", "vfgrasp.Episode(load('fig4')).step_until(float('nan'))",
     "ValueError", r"t must be a finite time \[s\]; got nan"),
    ("step_until_a_string", "vfgrasp.Episode(load('fig4')).step_until('1')",
     "TypeError", r"t: float"),
    ("render_no_camera", "vfgrasp.render(load('paper_table2'), 0.1)",
     "Error", r"the scenario has no camera"),
    ("render_nan", "vfgrasp.render(load('fig4'), float('nan'))",
     "ValueError", r"t = nan is outside"),
    ("run_out_not_a_path", "vfgrasp.run(load('paper_table2'), out=5)",
     "TypeError", r"run\(out\) must be a path \(a str or an os\.PathLike"),
    ("load_scenario_int", "vfgrasp.load_scenario(42)",
     "TypeError", r"load_scenario\(file\) must be a path .*; got an int 42"),
    ("load_scenario_none", "vfgrasp.load_scenario(None)",
     "TypeError", r"load_scenario\(file\) must be a path .*; got None"),
    ("overrides_a_string",
     "vfgrasp.load_scenario(ROOT / 'experiments' / 'fig4.yaml', overrides='duration_s=2')",
     "TypeError", r"a list of 'a\.b=value' strings \(one override: put it in a list, "
                  r"\['a\.b=value'\]\); got the str 'duration_s=2'"),
    ("overrides_an_int", "vfgrasp.load_scenario(ROOT / 'experiments' / 'fig4.yaml', overrides=5)",
     "TypeError", r"must be a dict .*; got an int 5"),
    ("overrides_item_not_a_string",
     "vfgrasp.load_scenario(ROOT / 'experiments' / 'fig4.yaml', overrides=['duration_s=2', 3])",
     "TypeError", r"each item of the list must be a str 'a\.b=value'; got an int 3"),
    ("overrides_key_not_a_string",
     "vfgrasp.load_scenario(ROOT / 'experiments' / 'fig4.yaml', overrides={3: 1})",
     "TypeError", r"a key of the dict must be a str 'a\.b\.c'; got an int 3"),
    ("overrides_value_not_json",
     "vfgrasp.load_scenario(ROOT / 'experiments' / 'fig4.yaml', overrides={'duration_s': object()})",
     "TypeError", r"the value of 'duration_s' must be a str, number, bool, list or dict"),
    # ---- must run without an exception (and without a crash) ----
    ("frame_kept_after_the_episode",
     "ep = step()\n"
     "f = ep.frame\n"
     "del ep; gc.collect()\n"
     "assert f.rgb.shape == (480, 640, 3) and int(f.bgr.sum()) > 0",
     None, r""),
    ("estimator_frame_kept_after_the_call",
     "kept = []\n"
     "def g(frame, camera):\n"
     "    kept.append(frame)\n"
     "    return None\n"
     "ep = step(estimator=g)\n"
     "del ep; gc.collect()\n"
     "assert len(kept) > 3 and all(int(k.bgr.sum()) > 0 for k in kept)",
     None, r""),
    ("pathlike_everywhere",
     "sc = vfgrasp.load_scenario(ROOT / 'experiments' / 'paper_table2.yaml',\n"
     "                           overrides=('duration_s=0.1', 'output.plot=false'))\n"
     "out = pathlib.Path(tempfile.mkdtemp()) / 'run'\n"
     "vfgrasp.run(sc, out=out, video=False)\n"
     "assert (out / 'trace.csv').is_file()\n"
     "import shutil; shutil.rmtree(out.parent)",
     None, r""),
]


def run_case(body, root, cwd):
    # In a folder of its own: a case that wrongly writes (e.g. out=5) must not write into the tree.
    code = PRELUDE + "def case():\n" + textwrap.indent(body, "    ") + "\n" + EPILOGUE
    env = dict(os.environ, VFGRASP_ROOT=str(root))
    return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                          timeout=600, cwd=cwd)


@pytest.mark.parametrize("body, expected, message", [c[1:] for c in CASES],
                         ids=[c[0] for c in CASES])
def test_misuse_raises_a_clear_exception_and_never_crashes(body, expected, message, root,
                                                          tmp_path):
    done = run_case(body, root, tmp_path)
    output = done.stdout + done.stderr
    assert done.returncode >= 0, f"killed by signal {-done.returncode}:\n{output}"
    if expected is None:
        assert done.returncode == 0 and "NO EXCEPTION" in done.stdout, output
        return
    assert done.returncode == 3, f"no exception (exit {done.returncode}):\n{output}"
    raised = re.search(r"^RAISED (\w+): (.*)", done.stdout, re.M | re.S)
    assert raised, output
    assert raised.group(1) == expected, output
    assert re.search(message, raised.group(2), re.S), output
    assert not any(tmp_path.iterdir()), f"a refused case wrote {list(tmp_path.iterdir())}"


def test_the_cli_and_python_refuse_a_camera_less_estimator_run_alike(experiment, vfgrasp_bin):
    # The CLI's message for variant 'paper' without a camera, and Python's for a controller that
    # reads the estimator without one: one check, one text.
    cli = subprocess.run([vfgrasp_bin, "run", experiment("paper_table2"), "--set",
                          "controller.variant=paper", "--quiet"], capture_output=True, text=True)
    assert cli.returncode == 2, cli.stderr
    import vfgrasp
    with pytest.raises(vfgrasp.ConfigError) as caught:
        vfgrasp.Episode(vfgrasp.load_scenario(experiment("paper_table2")),
                        controller=lambda inp: None, pose_source="estimator")
    assert caught.value.key == "controller"
    assert caught.value.reason.replace("python:<lambda>", "paper") in cli.stderr
