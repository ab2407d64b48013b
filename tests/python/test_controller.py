"""Python controllers in the loop: the numpy paper controller reproduces the C++ one; a Python
exception ends the episode with status error and is re-raised with its traceback."""
import re

import numpy as np
import pytest

import vfgrasp
from paper_controller import PaperController

POSITION_COLUMNS = ("x", "y", "z", "xc_x", "xc_y", "xc_z", "qw", "qx", "qy", "qz")


def test_numpy_paper_controller_reproduces_the_cpp_trace(experiment):
    sc = vfgrasp.load_scenario(experiment("paper_ground_truth"), overrides={"duration_s": 2.0})
    cpp = vfgrasp.run(sc)
    py = vfgrasp.run(sc, controller=PaperController())
    assert py["summary"]["controller"] == "python:PaperController"
    assert py["summary"]["status"] == "ok"
    assert len(py["trace"]["t"]) == len(cpp["trace"]["t"]) == 201
    for column in POSITION_COLUMNS:
        assert np.max(np.abs(py["trace"][column] - cpp["trace"][column])) < 1e-9, column
    # The torque's parts are the function's own: unknown in the trace.
    assert np.isnan(py["trace"]["u_s_norm"]).all()
    assert np.max(np.abs(py["trace"]["u_norm"] - cpp["trace"]["u_norm"])) < 1e-6


def test_the_input_holds_what_the_paper_law_needs(experiment):
    seen = []

    def record(inp):
        seen.append(inp)
        return np.zeros(18)

    ep = vfgrasp.Episode(vfgrasp.load_scenario(experiment("paper_ground_truth")), controller=record)
    ep.step_until(0.0025)
    inp = seen[-1]
    assert inp.J_tip.shape == (3, 3, 18) and inp.J_omega.shape == (3, 3, 18)
    assert inp.tip_positions.shape == (3, 3) and inp.tip_rotations.shape == (3, 3, 3)
    assert inp.q.shape == (18,) and inp.damping.shape == (18,) and len(inp.radii) == 3
    assert abs(inp.t - 0.002) < 1e-12  # the 1 kHz controller's last update
    np.testing.assert_allclose(inp.x_c, inp.tip_positions.mean(axis=0), atol=1e-15)
    assert inp.measurement is not None  # the oracle's true pose
    np.testing.assert_allclose(inp.measurement["position"], ep.object_pose["position"], atol=1e-3)
    assert not inp.what_if


def test_an_exception_in_the_controller_ends_the_episode_and_is_reraised(experiment):
    def failing(inp):
        if inp.t >= 0.05:
            raise ZeroDivisionError("controller broke at t = %.3f" % inp.t)
        return np.zeros(18)

    ep = vfgrasp.Episode(vfgrasp.load_scenario(experiment("paper_ground_truth")),
                         controller=failing)
    with pytest.raises(ZeroDivisionError, match="controller broke") as caught:
        ep.step_until(1.0)
    assert "failing" in [frame.name for frame in caught.traceback]
    assert ep.done and ep.status == "error"
    assert "ZeroDivisionError" in ep.summary["status_detail"]
    assert not ep.step()  # an ended run stays ended


def test_a_wrong_return_value_is_a_clear_error(experiment):
    ep = vfgrasp.Episode(vfgrasp.load_scenario(experiment("paper_ground_truth")),
                         controller=lambda inp: np.zeros(5))
    with pytest.raises(ValueError, match=re.escape("shape (5,), expected (18,)")):
        ep.step()
    assert ep.status == "error"
    ep = vfgrasp.Episode(vfgrasp.load_scenario(experiment("paper_ground_truth")),
                         controller=lambda inp: (np.zeros(18), "sideways"))
    with pytest.raises(ValueError, match="mode 'sideways' is not one of"):
        ep.step()


def test_run_reraises_and_writes_nothing(experiment, tmp_path):
    def failing(inp):
        raise KeyError("no")

    sc = vfgrasp.load_scenario(experiment("paper_ground_truth"), overrides={"duration_s": 0.2})
    with pytest.raises(KeyError):
        vfgrasp.run(sc, out=str(tmp_path / "out"), controller=failing)
    assert not (tmp_path / "out").exists()


def test_pose_source_names_come_from_the_table(experiment):
    sc = vfgrasp.load_scenario(experiment("paper_ground_truth"))
    with pytest.raises(ValueError, match=re.escape("pose_source must be one of estimator | truth")):
        vfgrasp.Episode(sc, controller=lambda inp: np.zeros(18), pose_source="camera")
