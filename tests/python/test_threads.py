"""Long C++ work releases the GIL: a run in a thread lets the main thread progress."""
import threading
import time

import vfgrasp


def test_a_run_in_a_thread_lets_the_main_thread_progress(experiment):
    sc = vfgrasp.load_scenario(experiment("paper_ground_truth"), overrides={"duration_s": 3.0})
    result = {}
    worker = threading.Thread(target=lambda: result.update(vfgrasp.run(sc)))
    ticks = 0
    start = time.monotonic()
    worker.start()
    while worker.is_alive():
        ticks += 1  # pure-Python work: runs only while the GIL is free
        time.sleep(0)
    elapsed = time.monotonic() - start
    worker.join()
    assert result["summary"]["status"] == "ok"
    assert elapsed > 0.05
    assert ticks > 1000, f"the main thread ran {ticks} times in {elapsed:.2f} s"
