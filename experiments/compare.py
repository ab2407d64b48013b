#!/usr/bin/env python3
"""Runs scenarios under several variants (vfgrasp run --set ...) and tabulates their summaries.

Example (the controller comparison of the README):
  experiments/compare.py --scenario experiments/fig4.yaml --scenario experiments/frameout.yaml \\
      --variant "paper=" --variant "hold_last=controller.variant=hold_last" \\
      --out results/compare_controllers

A variant is LABEL=OVERRIDES, OVERRIDES a ';'-separated list of key.path=value (may be empty).
Writes DIR/table.md (Markdown) and DIR/results.json, and prints the table.
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))

COLUMNS = {
    "status": ("status", lambda s: s["status"]),
    "grasp": ("grasp kept", lambda s: "yes" if s["grasp_kept"] else "no"),
    "final": ("final error [mm / deg]",
              lambda s: f"{1e3 * s['final_position_error_m']:.2f} / {s['final_attitude_error_deg']:.2f}"),
    "converged": ("converged at [s]", lambda s: num(s["time_to_converge_s"], ".1f")),
    "outages": ("unavailable [s]", lambda s: ", ".join(
        f"{a:.2f}-{b:.2f}" for a, b in s["unavailable_intervals"][:4]) +
        (f" (+{len(s['unavailable_intervals']) - 4})" if len(s["unavailable_intervals"]) > 4 else "") or "-"),
    "at_loss": ("error at loss [mm]", lambda s: mm(s["position_error_at_loss_m"])),
    "at_recovery": ("error at recovery [mm]", lambda s: mm(s["position_error_at_recovery_m"])),
    "max_outage": ("max error while lost [mm]", lambda s: mm(s["max_position_error_during_outage_m"])),
    "jump": ("torque jump at loss [%]", lambda s: pct(s["max_switch_torque_jump_ratio"])),
    "switches": ("switches", lambda s: str(s["switch_count"])),
    "dr": ("dr range [mm]", lambda s: f"{1e3 * s['min_dr_m']:.1f}-{1e3 * s['max_dr_m']:.1f}"),
    "rtf": ("real-time factor", lambda s: f"{s['real_time_factor']:.1f}"),
}
DEFAULT_COLUMNS = "status,grasp,final,converged,outages,at_loss,at_recovery,max_outage,jump"


def num(v, spec):
    return "-" if v is None else format(v, spec)


def mm(v):
    return "-" if v is None else f"{1e3 * v:.1f}"


def pct(v):
    return "-" if v is None else f"{100 * v:.2f}"


def run_one(job):
    vfgrasp, scenario, label, sets, out, extra = job
    cmd = [vfgrasp, "run", scenario, "--quiet", "--no-video", "--out", out, "--set", "output.plot=false"]
    for s in sets + extra:
        cmd += ["--set", s]
    code = subprocess.call(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    summary_file = os.path.join(out, "summary.json")
    if code == 2 or not os.path.exists(summary_file):
        raise SystemExit(f"vfgrasp rejected {scenario} [{label}] (exit {code})")
    with open(summary_file) as f:
        return json.load(f)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--vfgrasp", default=os.path.join(HERE, "..", "build", "vfgrasp"))
    p.add_argument("--scenario", action="append", required=True)
    p.add_argument("--variant", action="append", default=None, help="LABEL=k=v;k=v")
    p.add_argument("--set", action="append", default=[], help="override applied to every run")
    p.add_argument("--columns", default=DEFAULT_COLUMNS, help=",".join(COLUMNS))
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--out", default="results/compare")
    a = p.parse_args()
    variants = []
    for v in a.variant or ["default="]:
        label, _, sets = v.partition("=")
        variants.append((label, [s for s in sets.split(";") if s]))
    columns = a.columns.split(",")
    unknown = [c for c in columns if c not in COLUMNS]
    if unknown:
        sys.exit(f"unknown columns: {unknown}")
    jobs = []
    for scenario in a.scenario:
        name = os.path.splitext(os.path.basename(scenario))[0]
        for label, sets in variants:
            jobs.append((a.vfgrasp, scenario, label, sets, os.path.join(a.out, name, label), a.set))
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        summaries = list(pool.map(run_one, jobs))
    lines = ["| scenario | variant | " + " | ".join(COLUMNS[c][0] for c in columns) + " |",
             "|---|---|" + "---|" * len(columns)]
    records = []
    for job, s in zip(jobs, summaries):
        name = os.path.splitext(os.path.basename(job[1]))[0]
        lines.append(f"| {name} | {job[2]} | " + " | ".join(COLUMNS[c][1](s) for c in columns) + " |")
        records.append({"scenario": name, "variant": job[2], "overrides": job[3], "summary": s})
    text = "\n".join(lines) + "\n"
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "table.md"), "w") as f:
        f.write(text)
    with open(os.path.join(a.out, "results.json"), "w") as f:
        json.dump(records, f, indent=1)
    print(text)


if __name__ == "__main__":
    main()
