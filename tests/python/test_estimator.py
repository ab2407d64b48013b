"""Python estimators in the loop: cv2.aruco in place of the built-in pipeline on fig4; the
loop's availability and switching act on what the estimator returns."""
import numpy as np
import pytest

import vfgrasp
from aruco_estimator import ArucoEstimator

FPS = 30.0
CONTROL_PERIOD_S = 1e-3


def test_aruco_estimator_keeps_the_grasp_and_switches_with_the_plate(experiment):
    # fig4 to 9 s: the plate covers the tags from ~3.4 s to ~6.9 s.
    sc = vfgrasp.load_scenario(experiment("fig4"), overrides={"duration_s": 9.0})
    builtin = vfgrasp.run(sc)["summary"]
    aruco = vfgrasp.run(sc, estimator=ArucoEstimator())["summary"]
    assert aruco["status"] == "ok" and aruco["grasp_kept"]
    assert aruco["switch_count"] == builtin["switch_count"] == 2
    assert len(aruco["unavailable_intervals"]) == len(builtin["unavailable_intervals"]) == 1
    # Interval ends fall on the 1 kHz control updates: two frames plus one update at most.
    tolerance = 2.0 / FPS + CONTROL_PERIOD_S + 1e-9
    for a, b in zip(aruco["unavailable_intervals"][0], builtin["unavailable_intervals"][0]):
        assert abs(a - b) <= tolerance, (aruco["unavailable_intervals"],
                                         builtin["unavailable_intervals"])
    assert aruco["final_position_error_m"] < 0.03


def test_reasons_and_poses_reach_the_loop(experiment):
    calls = []
    episode = {}
    returned = {}  # frame index -> the world pose the estimator's X_CO stands for

    def truth_then_reason(frame, camera):
        calls.append((frame.index, frame.t_capture))
        assert frame.rgb.shape == (camera.height, camera.width, 3)
        assert not frame.rgb.flags.writeable
        np.testing.assert_array_equal(frame.rgb, frame.bgr[..., ::-1])
        if frame.index >= 5:
            return None, "ambiguous", "told so"
        # The object's pose now, in the camera frame.
        X_CO = np.linalg.inv(frame.X_WC) @ pose_matrix(episode["ep"].object_pose)
        returned[frame.index] = frame.X_WC @ X_CO
        return X_CO

    sc = vfgrasp.load_scenario(experiment("fig4"))
    ep = episode["ep"] = vfgrasp.Episode(sc, estimator=truth_then_reason)
    ep.step_until(0.1)
    # The loop releases exactly what the estimator returned for that frame (after the latency).
    m = ep.measurement
    assert m is not None and m["frame"] in returned
    np.testing.assert_allclose(m["position"], returned[m["frame"]][:3, 3], atol=1e-12)
    np.testing.assert_allclose(m["rotation"], returned[m["frame"]][:3, :3], atol=1e-12)
    assert m["t_release"] >= m["t_capture"]
    ep.step_until(0.4)
    assert ep.measurement is None and ep.measurement_reason == "ambiguous"
    assert ep.availability == "invalid_measurement"
    assert [i for i, _ in calls] == list(range(len(calls)))
    assert ep.summary["unavailable_reasons"]["ambiguous"] >= 5


def pose_matrix(pose):
    X = np.eye(4)
    X[:3, :3] = pose["rotation"]
    X[:3, 3] = pose["position"]
    return X


def test_an_exception_in_the_estimator_is_reraised(experiment):
    def broken(frame, camera):
        raise RuntimeError("estimator broke")

    ep = vfgrasp.Episode(vfgrasp.load_scenario(experiment("fig4")), estimator=broken)
    with pytest.raises(RuntimeError, match="estimator broke"):
        ep.step_until(0.5)
    assert ep.status == "error"
    ep = vfgrasp.Episode(vfgrasp.load_scenario(experiment("fig4")),
                         estimator=lambda frame, camera: (None, "sleepy"))
    with pytest.raises(ValueError, match="reason 'sleepy' is not one of"):
        ep.step_until(0.5)


def test_a_pose_may_be_a_nested_list_or_a_pair(experiment):
    episode = {}

    def as_list(frame, camera):
        X_CO = np.linalg.inv(frame.X_WC) @ pose_matrix(episode["ep"].object_pose)
        if frame.index % 2:
            return X_CO[:3, :3], X_CO[:3, 3]
        return X_CO.tolist()  # 4 lists of 4 numbers

    ep = episode["ep"] = vfgrasp.Episode(vfgrasp.load_scenario(experiment("fig4")),
                                         estimator=as_list)
    ep.step_until(0.2)
    assert ep.measurement is not None and ep.summary["valid_frames"] == ep.summary["camera_frames"]
