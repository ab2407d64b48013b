#!/usr/bin/env python3
"""Measures what each deviation from Table 2 does: runs experiments/paper_table2.yaml with one
field changed at a time (vfgrasp run --set) and prints a Markdown table of the outcomes.
The base time step is the scenario's (0.5 ms); two variants check 0.25 ms and 1 ms.

Usage: experiments/deviation_study.py [--vfgrasp build/vfgrasp] [--out results/deviation_study]
                                      [--duration 90]
"""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))

VARIANTS = [
    ("Table 2 as printed", []),
    ("finger damping x5", ["controller.finger_damping_scale=5"]),
    ("finger damping x7", ["controller.finger_damping_scale=7"]),
    ("finger damping x10 (paper_ground_truth)", ["controller.finger_damping_scale=10"]),
    ("arm x10, fingers x30", ["controller.arm_damping_scale=10", "controller.finger_damping_scale=30"]),
    ("rolling resistance 0.03 m", ["contact.rolling_mu_m=0.03"]),
    ("rolling resistance 0.05 m", ["contact.rolling_mu_m=0.05"]),
    ("finger damping x10, dt 0.25 ms", ["controller.finger_damping_scale=10", "physics.dt_s=0.00025"]),
    ("finger damping x10, dt 1 ms", ["controller.finger_damping_scale=10", "physics.dt_s=0.001"]),
]


def fmt(v, spec):
    return "-" if v is None else format(v, spec)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--vfgrasp", default=os.path.join(HERE, "..", "build", "vfgrasp"))
    p.add_argument("--out", default="results/deviation_study")
    p.add_argument("--duration", type=float, default=90.0)
    a = p.parse_args()
    rows = []
    for i, (label, sets) in enumerate(VARIANTS):
        out = os.path.join(a.out, f"variant_{i}")
        cmd = [a.vfgrasp, "run", os.path.join(HERE, "paper_table2.yaml"), "--quiet", "--out", out,
               "--set", f"duration_s={a.duration}", "--set", "output.plot=false"]
        for s in sets:
            cmd += ["--set", s]
        print(f"[{i + 1}/{len(VARIANTS)}] {label}", file=sys.stderr, flush=True)
        code = subprocess.call(cmd, stdout=subprocess.DEVNULL)
        if code == 2:
            sys.exit(f"vfgrasp rejected the variant '{label}'")
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
        eq = s["equilibrium"]
        rows.append("| {} | {} | {:.2f} | {} | {} | {} / {} | {} | {} | {} |".format(
            label, s["status"], s["sim_time_s"], "yes" if s["grasp_kept"] else "no",
            fmt(s["time_to_converge_s"], ".1f"),
            fmt(s["final_position_error_m"] * 1e3 if s["final_position_error_m"] is not None else None, ".2f"),
            fmt(s["final_attitude_error_deg"], ".2f"),
            "{:.2f}/{:.2f}/{:.2f}".format(*eq["normal_force_N"]) if s["status"] == "ok" else "-",
            fmt(100 * eq["max_balance_error"], ".1f") if s["status"] == "ok" else "-",
            fmt(s["real_time_factor"], ".1f")))
    header = [
        f"Deviations from Table 2, {a.duration:g} s runs of paper_table2.yaml with one change each",
        "",
        "| variant | status | ended at [s] | grasp kept | converged (5 mm, 2 deg) at [s] "
        "| final error [mm / deg] | end forces f1/f2/f3 [N] | off pure-normal balance [%] "
        "| real-time factor |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    text = "\n".join(header + rows) + "\n"
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "table.md"), "w") as f:
        f.write(text)
    print(text)


if __name__ == "__main__":
    main()
