"""Long C++ work releases the GIL: a run in a thread lets the main thread progress."""
import os
import threading

import vfgrasp


def test_a_run_in_a_thread_lets_the_main_thread_progress(experiment, tmp_path):
    # The run's staging folder exists only inside the C++ call (made after it released the GIL,
    # gone at its commit): the main thread can see it only by running Python code during the
    # run. No clock: the events and their order say it.
    sc = vfgrasp.load_scenario(experiment("paper_ground_truth"), overrides={"duration_s": 3.0})
    out = tmp_path / "out"
    events, result = [], {}

    def work():
        result.update(vfgrasp.run(sc, out=out, video=False))
        events.append("run returned")

    worker = threading.Thread(target=work)
    worker.start()
    while worker.is_alive() and not events:
        if any(name.startswith(".out.partial-") for name in os.listdir(tmp_path)):
            events.append("main thread saw the run's staging folder")
    worker.join()
    assert events == ["main thread saw the run's staging folder", "run returned"]
    assert result["summary"]["status"] == "ok"
    assert (out / "summary.json").is_file()
    assert not [name for name in os.listdir(tmp_path) if name.startswith(".")]
