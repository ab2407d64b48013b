"""What Python sees of the camera: ep.frame equals `vfgrasp render`'s rgb.png byte for byte (the
whole image by default, its region of interest with regions=True); the trace is the same either
way."""
import subprocess

import cv2
import numpy as np

import vfgrasp


def test_episode_frame_equals_the_render_commands_png(experiment, vfgrasp_bin, tmp_path):
    sc = vfgrasp.load_scenario(experiment("fig4"))
    ep = vfgrasp.Episode(sc, regions=True)
    ep.step_until(1.0)
    frame = ep.frame
    assert frame.index == 29 and abs(frame.t_capture - 29 / 30) < 1e-6
    out = tmp_path / "render"
    subprocess.run([vfgrasp_bin, "render", experiment("fig4"), "--at", repr(frame.t_capture),
                    "--out", str(out), "--quiet"], check=True)
    png = cv2.imread(str(out / "rgb.png"), cv2.IMREAD_UNCHANGED)  # B G R
    # The loop rendered only its region of interest: exactly that part of the whole image.
    x, y, w, h = frame.region
    assert frame.extent == "region" and frame.whole_reason is None and w * h < 640 * 480 / 2
    assert frame.bgr.shape == (h, w, 3)
    assert np.array_equal(png[y:y + h, x:x + w], frame.bgr)
    assert np.array_equal(png[y:y + h, x:x + w, ::-1], frame.rgb)
    # By default (and with regions off in the scenario) the loop's frame is the whole image.
    for whole in (vfgrasp.Episode(sc), vfgrasp.Episode(vfgrasp.load_scenario(
            experiment("fig4"), overrides={"estimation.roi.mode": "off"}), regions=True)):
        whole.step_until(1.0)
        assert whole.frame.extent == "whole" and whole.frame.whole_reason == "off"
        assert whole.frame.region == (0, 0, 640, 480)
        assert np.array_equal(png, whole.frame.bgr)
    # vfgrasp.render gives the same image and the tags' ground truth.
    view = vfgrasp.render(sc, frame.t_capture)
    assert np.array_equal(view["bgr"], png)
    assert {t["id"] for t in view["tags"]} == set(range(8))
    ids = cv2.imread(str(out / "mask_ids.png"), cv2.IMREAD_UNCHANGED)
    assert np.array_equal(view["mask"], ids)


def test_frames_are_snapshots_and_depth_comes_when_asked(experiment):
    sc = vfgrasp.load_scenario(experiment("fig4"))
    ep = vfgrasp.Episode(sc, depth_and_mask=True)
    ep.step_until(0.2)
    first = ep.frame
    kept = first.rgb.copy()
    ep.step_until(0.5)
    assert ep.frame.index > first.index
    assert np.array_equal(first.rgb, kept)  # the snapshot did not change
    assert first.depth.dtype == np.float32 and first.mask.dtype == np.uint16
    assert first.depth.max() > 0.1
    assert vfgrasp.Episode(sc).frame is None


def test_whole_frames_by_default_and_the_same_trace_with_regions(experiment):
    # Regions of interest are exact: the same trace, byte for byte, with and without them.
    sc = vfgrasp.load_scenario(experiment("fig4"), overrides={"duration_s": 2.0})
    whole, regions = vfgrasp.Episode(sc), vfgrasp.Episode(sc, regions=True)
    whole_run, region_run = whole.run(), regions.run()
    assert region_run["summary"]["capture_extents"].get("region", 0) > 40
    assert set(whole_run["summary"]["capture_extents"]) == {"off"}
    assert whole.frame.bgr.shape == (480, 640, 3) and whole.frame.extent == "whole"
    assert whole_run["trace"].keys() == region_run["trace"].keys()
    for column, values in whole_run["trace"].items():
        assert values.tobytes() == region_run["trace"][column].tobytes(), column
