#!/usr/bin/python3
"""Benchmarks of Python in the loop: the real-time factor of paper_ground_truth with the numpy
controller against the C++ one, and the cost per call of Python estimators on the camera's
640x480 frames (fig4), against the built-in AprilTag pipeline.

Run it:  PYTHONPATH=build/python:experiments/python /usr/bin/python3 experiments/python/bench_python.py \
             [--controller-seconds 10] [--estimator-seconds 3] [--repeats 3] [--json FILE]
"""
import argparse
import json
import platform
import statistics

import numpy as np

import vfgrasp
from aruco_estimator import ArucoEstimator
from paper_controller import PaperController


def no_op(frame, camera):
    return None


def copy_rgb(frame, camera):
    np.copy(frame.rgb)  # R G B: a view with a negative channel stride, copied
    return None


def copy_bgr(frame, camera):
    np.copy(frame.bgr)  # B G R: a plain view, copied
    return None


def controller_rtf(seconds, repeats):
    sc = vfgrasp.load_scenario("experiments/paper_ground_truth.yaml",
                               overrides={"duration_s": seconds, "output.plot": False})
    rows = {}
    for name, make in (("C++ oracle (paper law, true pose)", lambda: None),
                       ("numpy PaperController, true pose", PaperController)):
        rtf = [vfgrasp.run(sc, controller=make())["summary"]["real_time_factor"]
               for _ in range(repeats)]
        rows[name] = statistics.median(rtf)
    return rows


def estimator_costs(seconds, repeats):
    sc = vfgrasp.load_scenario("experiments/fig4.yaml",
                               overrides={"duration_s": seconds, "output.plot": False})
    rows = {}
    for name, make in (("built-in apriltag (detect + pose)", lambda: None),
                       ("python no-op (call overhead)", lambda: no_op),
                       ("python np.copy(frame.rgb)", lambda: copy_rgb),
                       ("python np.copy(frame.bgr)", lambda: copy_bgr),
                       ("python cv2.aruco + solvePnP", ArucoEstimator)):
        per_call = []
        for _ in range(repeats):
            s = vfgrasp.run(sc, estimator=make())["summary"]
            t = s["stage_wall_time_s"]
            per_call.append((t["detect"] + t["pose"]) / s["camera_frames"])
        rows[name] = statistics.median(per_call) * 1e3
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--controller-seconds", type=float, default=10.0)
    parser.add_argument("--estimator-seconds", type=float, default=3.0)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", help="also write the figures here")
    args = parser.parse_args()
    machine = f"{platform.processor() or platform.machine()}, {platform.python_version()}"
    rtf = controller_rtf(args.controller_seconds, args.repeats)
    print(f"paper_ground_truth, {args.controller_seconds:g} s, median of {args.repeats}:")
    for name, value in rtf.items():
        print(f"  {name:36s} {value:6.2f}x real time")
    costs = estimator_costs(args.estimator_seconds, args.repeats)
    print(f"estimator per 640x480 frame (fig4, {args.estimator_seconds:g} s), median of "
          f"{args.repeats}:")
    for name, value in costs.items():
        print(f"  {name:36s} {value:7.3f} ms")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"controller_real_time_factor": rtf, "estimator_ms_per_frame": costs,
                       "machine": machine}, f, indent=2)


if __name__ == "__main__":
    main()
