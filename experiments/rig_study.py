#!/usr/bin/python3
"""fig4 seen by one camera and by a rig of two (assets/rigs/one.yaml, two.yaml): the time the
pose is unavailable, the switches, the final error, and the pose error of the measurements the
controller got, on the capture instants where both runs had a valid one.

Each run is `vfgrasp run experiments/fig4.yaml --set cameras=RIG` with a trace at the control
rate (1 kHz), so that the true pose at a measurement's capture time is the trace row at
t - measurement_age_s (within the 0.5 ms physics step: ~10 um at the prism's speed). Prints a
Markdown table; `--out DIR` keeps the runs.

    /usr/bin/python3 experiments/rig_study.py [--vfgrasp build/vfgrasp] [--out DIR]
"""

import argparse
import csv
import json
import math
import os
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RIGS = [("one camera (front)", "one.yaml"), ("two cameras (front + side)", "two.yaml")]


def percentile(values, q):
    v = sorted(values)
    if not v:
        return math.nan
    k = (len(v) - 1) * q / 100.0
    lo, hi = math.floor(k), math.ceil(k)
    return v[lo] + (v[hi] - v[lo]) * (k - lo)


def quat_angle_deg(a, b):
    dot = abs(sum(x * y for x, y in zip(a, b)))
    return math.degrees(2.0 * math.acos(min(1.0, dot)))


def measurements(trace_file):
    """{capture time [ms]: (position error [mm], attitude error [deg])} of each valid measurement
    the loop received, against the true pose at its capture time."""
    with open(trace_file) as f:
        rows = list(csv.DictReader(f))
    truth = {round(float(r["t"]) * 1000): r for r in rows}
    out = {}
    for r in rows:
        if r["est_x"] in ("", "nan") or r["measurement_age_s"] in ("", "nan"):
            continue
        t_c = round((float(r["t"]) - float(r["measurement_age_s"])) * 1000)
        if t_c in out or t_c not in truth:
            continue
        g = truth[t_c]
        dp = math.dist([float(r[k]) for k in ("est_x", "est_y", "est_z")],
                       [float(g[k]) for k in ("x", "y", "z")])
        da = quat_angle_deg([float(r[k]) for k in ("est_qw", "est_qx", "est_qy", "est_qz")],
                            [float(g[k]) for k in ("qw", "qx", "qy", "qz")])
        out[t_c] = (1000.0 * dp, da)
    return out


def run(vfgrasp, rig, out):
    subprocess.run([vfgrasp, "run", os.path.join(ROOT, "experiments", "fig4.yaml"), "--out", out,
                    "--quiet", "--no-video", "--force", "--set", f"cameras=../assets/rigs/{rig}",
                    "--set", "output.trace_rate_hz=1000", "--set", "output.plot=false"],
                   check=False)
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--vfgrasp", default=os.path.join(ROOT, "build", "vfgrasp"))
    ap.add_argument("--out", default=None, help="keep the runs here")
    args = ap.parse_args()
    base = args.out or tempfile.mkdtemp(prefix="rig_study_")
    results = []
    for label, rig in RIGS:
        out = os.path.join(base, rig.replace(".yaml", ""))
        summary = run(args.vfgrasp, rig, out)
        results.append((label, summary, measurements(os.path.join(out, "trace.csv"))))
    common = set.intersection(*(set(m) for _, _, m in results))
    print(f"| rig | unavailable [s] | intervals | switches | final error [mm / deg] | "
          f"pose error on {len(common)} common captures, median / p95 [mm] | [deg] |")
    print("|---|---|---|---|---|---|---|")
    for label, s, m in results:
        total = sum(t1 - t0 for t0, t1 in s["unavailable_intervals"])
        spans = ", ".join(f"{t0:.2f}-{t1:.2f}" for t0, t1 in s["unavailable_intervals"][:4])
        if len(s["unavailable_intervals"]) > 4:
            spans += ", ..."
        p = [m[t][0] for t in common]
        a = [m[t][1] for t in common]
        print(f"| {label} | {total:.3f} | {spans or '-'} | {s['switch_count']} | "
              f"{1000 * s['final_position_error_m']:.2f} / {s['final_attitude_error_deg']:.2f} | "
              f"{percentile(p, 50):.3f} / {percentile(p, 95):.3f} | "
              f"{percentile(a, 50):.4f} / {percentile(a, 95):.4f} |")
    for label, s, _ in results:
        for c in s.get("cameras", []):
            print(f"  {label}: camera {c['name']}: {c['valid_frames']}/{c['frames']} frames with "
                  f"its own pose, {c['fused_contributions']} fused measurements used its tags")


if __name__ == "__main__":
    main()
