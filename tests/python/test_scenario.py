"""load_scenario: overrides, the strict validation of the CLI, raised as vfgrasp.ConfigError."""
import json
import pathlib

import pytest

import vfgrasp


def test_shipped_scenario_loads_with_overrides(experiment):
    sc = vfgrasp.load_scenario(experiment("fig4"), overrides={
        "controller.variant": "hold_last", "duration_s": 2.5, "camera.realism.noise_sigma": 1.0})
    assert sc.name == "fig4"
    assert sc.controller == "hold_last"
    assert sc.duration_s == 2.5
    assert sc.has_camera
    echo = sc.to_dict()
    assert echo["controller"]["variant"] == "hold_last"
    assert echo["duration_s"] == 2.5


def test_a_wrong_key_names_file_line_and_key(tmp_path, experiment, root):
    text = open(experiment("paper_ground_truth")).read()
    text = text.replace("  rate_hz: 1000", "  rate_hz: 1000\n  rate_khz: 1")
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace("../assets/", f"{root}/assets/"))
    with pytest.raises(vfgrasp.ConfigError) as caught:
        vfgrasp.load_scenario(str(bad))
    e = caught.value
    assert isinstance(e, ValueError)
    assert e.file == str(bad)
    assert e.key == "controller.rate_khz"
    assert e.line == text.splitlines().index("  rate_khz: 1") + 1
    assert f"{bad}:{e.line}" in str(e)


def test_an_impossible_override_is_refused(experiment):
    with pytest.raises(vfgrasp.ConfigError) as caught:
        vfgrasp.load_scenario(experiment("fig4"), overrides={"controller.K_p": -1})
    assert caught.value.key == "controller.K_p"
    assert "load_scenario(overrides)" in str(caught.value)


def test_a_missing_file_is_a_config_error(tmp_path):
    with pytest.raises(vfgrasp.ConfigError):
        vfgrasp.load_scenario(str(tmp_path / "nowhere.yaml"))


def test_run_returns_the_summary_and_the_trace(experiment, tmp_path):
    sc = vfgrasp.load_scenario(experiment("paper_ground_truth"), overrides={"duration_s": 0.5})
    result = vfgrasp.run(sc)
    assert result["summary"]["status"] == "ok"
    assert result["summary"]["schema_version"] == 1
    trace = result["trace"]
    assert set(trace) == set(vfgrasp.TRACE_COLUMNS)
    assert trace["t"][0] == 0.0 and abs(trace["t"][-1] - 0.5) < 1e-12
    # out= writes what `vfgrasp run --out` writes, with the same trace.
    out = tmp_path / "run"
    written = vfgrasp.run(sc, out=str(out), video=False)
    assert (out / "trace.csv").is_file() and (out / "summary.json").is_file()
    header = (out / "trace.csv").read_text().splitlines()[0].split(",")
    assert header == list(vfgrasp.TRACE_COLUMNS)
    assert (written["trace"]["x"] == trace["x"]).all()
    # The summary dict has summary.json's keys (one list writes both), but the links summary.json
    # adds to the files beside it.
    on_disk = json.loads((out / "summary.json").read_text())
    assert set(written["summary"]) == set(on_disk) - {"scenario", "plot", "timeline"}
    assert on_disk["timeline"] == "timeline.png" and (out / "timeline.png").is_file()
    assert written["summary"]["camera_frames"] == on_disk["camera_frames"]


def test_paths_may_be_path_like_and_overrides_a_tuple(experiment, tmp_path):
    sc = vfgrasp.load_scenario(pathlib.Path(experiment("paper_ground_truth")),
                               overrides=("duration_s=0.2", "output.plot=false"))
    assert sc.duration_s == 0.2 and sc.file == experiment("paper_ground_truth")
    vfgrasp.run(sc, out=tmp_path / "run", video=False)
    assert (tmp_path / "run" / "trace.csv").is_file()
    with pytest.raises(TypeError, match="put it in a list"):
        vfgrasp.load_scenario(experiment("fig4"), overrides="duration_s=2")
