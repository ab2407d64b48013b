#!/usr/bin/python3
"""Runs one scenario with each built-in controller and plots their errors from the arrays that
vfgrasp.run returns (no CSV files involved).

Run it:  PYTHONPATH=build/python /usr/bin/python3 experiments/python/compare_controllers.py \
             [--scenario experiments/fig4.yaml] [--duration 20] [--out results/python_compare]
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import vfgrasp  # noqa: E402

CONTROLLERS = ("paper", "hold_last", "grasp_only", "oracle")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="experiments/fig4.yaml")
    parser.add_argument("--duration", type=float, default=20.0, help="simulated seconds")
    parser.add_argument("--out", default="results/python_compare")
    args = parser.parse_args()

    runs = {}
    for variant in CONTROLLERS:
        sc = vfgrasp.load_scenario(args.scenario, overrides={
            "controller.variant": variant, "duration_s": args.duration})
        runs[variant] = vfgrasp.run(sc)
        s = runs[variant]["summary"]
        print(f"{variant:10s}: status {s['status']}, grasp kept {s['grasp_kept']}, switches "
              f"{s['switch_count']}, final error {1e3 * s['final_position_error_m']:.2f} mm / "
              f"{s['final_attitude_error_deg']:.3f} deg")

    fig, (ax_p, ax_a) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    for variant, run in runs.items():
        trace = run["trace"]
        ax_p.plot(trace["t"], 1e3 * trace["position_error_m"], label=variant)
        ax_a.plot(trace["t"], trace["attitude_error_deg"], label=variant)
    paper = runs["paper"]["trace"]
    lost = paper["available"] < 0.5
    for ax in (ax_p, ax_a):
        ax.fill_between(paper["t"], 0, 1, where=lost, transform=ax.get_xaxis_transform(),
                        color="0.85", label="pose unavailable (paper run)")
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)
    ax_p.set_ylabel("position error [mm]")
    ax_a.set_ylabel("attitude error [deg]")
    ax_a.set_xlabel("t [s]")
    ax_p.legend(fontsize=8)
    ax_p.set_title(f"{os.path.basename(args.scenario)}: the four controllers")
    os.makedirs(args.out, exist_ok=True)
    png = os.path.join(args.out, "controllers.png")
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    print(f"plot in {png}")
    np.savez(os.path.join(args.out, "traces.npz"),
             **{f"{v}__{c}": a for v, r in runs.items() for c, a in r["trace"].items()})


if __name__ == "__main__":
    main()
