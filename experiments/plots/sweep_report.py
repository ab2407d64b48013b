#!/usr/bin/env python3
"""report.md and its plots for a vfgrasp sweep, from OUT/results.csv.

Usage: sweep_report.py OUT [NAME]
Per block: grasp-survival rate (Wilson 95 % interval) and final position error (median with a
bootstrap 95 % interval) against the block's swept condition, one series per controller (or, in
a block that keeps the controller and varies the camera rig, per rig); and a summary table. Survival means: the run ended "ok" with the grasp kept (all contacts, 0 < dr < 3 cm).
"""
import csv
import math
import os
import random
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

CONTROLLER = "controller.variant"
RIG = "cameras"  # a rig file (assets/rigs/*.yaml)
ORDER = ["paper", "hold_last", "grasp_only", "oracle"]
NOT_AXES = {CONTROLLER, RIG, "seed", "camera.realism.seed"}


def wilson(k, n, z=1.96):
    """Wilson score interval of k successes out of n."""
    if n == 0:
        return (math.nan, math.nan, math.nan)
    p = k / n
    d = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / d
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (p, max(0.0, centre - half), min(1.0, centre + half))


def median(values):
    v = sorted(values)
    n = len(v)
    if n == 0:
        return math.nan
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])


def bootstrap_median(values, seed, rounds=2000):
    """Median and its percentile-bootstrap 95 % interval (seeded: reproducible)."""
    if not values:
        return (math.nan, math.nan, math.nan)
    rng = random.Random(seed)
    meds = sorted(median([rng.choice(values) for _ in values]) for _ in range(rounds))
    return (median(values), meds[int(0.025 * rounds)], meds[int(0.975 * rounds) - 1])


def as_float(text):
    try:
        return float(text)
    except ValueError:
        return None


def x_axis(rows, parameters):
    """The block's swept condition: the first numeric parameter besides the controller and the
    rig that varies."""
    for p in parameters:
        if p in NOT_AXES or p.startswith("camera.realism.blur"):
            continue
        values = {as_float(r[p]) for r in rows if r[p] != ""}
        if len(values) > 1 and None not in values:
            return p
    return None


def series_of(rows, parameters):
    """What the block's series are: the controller, or the rig when only the rig varies."""
    if RIG in parameters and len({r[RIG] for r in rows}) > 1 and \
            len({r.get(CONTROLLER, "") for r in rows}) == 1:
        return RIG
    return CONTROLLER


def series_label(key, value):
    return os.path.splitext(os.path.basename(value))[0] if key == RIG else value


def fmt_ci(v, lo, hi, scale=1.0, digits=1):
    if math.isnan(v):
        return "-"
    return f"{v * scale:.{digits}f} [{lo * scale:.{digits}f}, {hi * scale:.{digits}f}]"


def main():
    out = sys.argv[1]
    name = sys.argv[2] if len(sys.argv) > 2 else os.path.basename(out.rstrip("/"))
    with open(os.path.join(out, "results.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    fixed = ["index", "id", "block"]
    metrics_start = list(rows[0].keys()).index("status") if rows else 0
    parameters = [k for k in (list(rows[0].keys())[:metrics_start] if rows else []) if k not in fixed]
    blocks = []
    for r in rows:
        if r["block"] not in blocks:
            blocks.append(r["block"])
    lines = [f"# Sweep report: {name}", "",
             f"{len(rows)} episodes. Survival = status ok and grasp kept (three contacts, "
             "0 < dr < 30 mm) the whole run; 95 % intervals: Wilson for rates, bootstrap "
             "(2000 resamples, seeded) for medians. Errors are the true pose's at the end of the "
             "run.", ""]
    table = ["| block | condition | controller / rig | episodes | survival | final position error "
             "[mm] | final attitude error [deg] | error at recovery [mm] | max error while lost "
             "[mm] | unavailable [s] | reacquired | switches |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for block in blocks:
        brows = [r for r in rows if r["block"] == block]
        axis = x_axis(brows, parameters)
        key = series_of(brows, parameters)
        first_seen = list(dict.fromkeys(r.get(key, "") for r in brows))  # rigs: file order
        controllers = sorted(first_seen, key=lambda c: ORDER.index(c) if c in ORDER
                             else len(ORDER) + first_seen.index(c))
        xs = sorted({as_float(r[axis]) for r in brows if axis and as_float(r[axis]) is not None})
        fig, ax = plt.subplots(1, 2, figsize=(12, 4.2))
        for ci, c in enumerate(controllers):
            surv, err = [], []
            for x in xs or [None]:
                sel = [r for r in brows if r.get(key, "") == c and
                       (x is None or as_float(r[axis]) == x)]
                ok = [r for r in sel if r["status"] == "ok" and r["grasp_kept"] == "1"]
                p, lo, hi = wilson(len(ok), len(sel))
                errors = [as_float(r["final_position_error_m"]) for r in sel
                          if as_float(r["final_position_error_m"]) is not None]
                m, mlo, mhi = bootstrap_median(errors, seed=1000 * ci + len(surv))
                att = [as_float(r["final_attitude_error_deg"]) for r in sel
                       if as_float(r["final_attitude_error_deg"]) is not None]
                rec = [as_float(r["position_error_at_recovery_m"]) for r in sel
                       if as_float(r["position_error_at_recovery_m"]) is not None]
                lost = [as_float(r["max_position_error_during_outage_m"]) for r in sel
                        if as_float(r["max_position_error_during_outage_m"]) is not None]
                reacq = sum(r["reacquired"] == "1" for r in sel)
                unavailable = median([as_float(r["unavailable_total_s"]) for r in sel
                                      if as_float(r["unavailable_total_s"]) is not None])
                switches = median([as_float(r["switch_count"]) for r in sel])
                surv.append((p, lo, hi))
                err.append((m, mlo, mhi))
                cond = "-" if x is None else f"{axis} = {x:g}"
                table.append(
                    f"| {block} | {cond} | {series_label(key, c) or '-'} | {len(sel)} | "
                    f"{fmt_ci(p, lo, hi, 100, 0)} % | {fmt_ci(m, mlo, mhi, 1e3)} | "
                    f"{median(att):.2f} | {median(rec) * 1e3:.1f} | {median(lost) * 1e3:.1f} | "
                    f"{unavailable:.2f} | {reacq}/{len(sel)} | {switches:.0f} |"
                    .replace("nan", "-"))
            if xs:
                offs = (ci - (len(controllers) - 1) / 2) * 0.02 * (max(xs) - min(xs) or 1)
                xx = [x + offs for x in xs]
                ax[0].errorbar(xx, [s[0] for s in surv], yerr=[[s[0] - s[1] for s in surv],
                               [s[2] - s[0] for s in surv]], marker="o", capsize=3, label=series_label(key, c))
                ax[1].errorbar(xx, [1e3 * e[0] for e in err],
                               yerr=[[1e3 * (e[0] - e[1]) for e in err],
                                     [1e3 * (e[2] - e[0]) for e in err]],
                               marker="o", capsize=3, label=series_label(key, c))
        if xs:
            ax[0].set_xlabel(axis)
            ax[1].set_xlabel(axis)
            ax[0].set_ylabel("grasp survival rate")
            ax[0].set_ylim(-0.05, 1.05)
            ax[1].set_ylabel("final position error [mm] (median)")
            ax[1].set_yscale("log")
            for a in ax:
                a.grid(alpha=0.3, which="both")
                a.legend(fontsize=8)
            fig.suptitle(f"{name}: {block}")
            fig.tight_layout()
            png = f"{block}.png"
            fig.savefig(os.path.join(out, png), dpi=100)
            lines += [f"## {block}: against {axis}", "", f"![{block}]({png})", ""]
        plt.close(fig)
    lines += ["## Summary table", ""] + table + [""]
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write("\n".join(lines))


if __name__ == "__main__":
    main()
