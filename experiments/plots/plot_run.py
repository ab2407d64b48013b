#!/usr/bin/env python3
"""Plot one vfgrasp run: object position and attitude against time, errors, fingertip
deformation and normal forces. Usage: plot_run.py trace.csv out.png [title] [pos_tol_m] [att_tol_deg]
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from trace_io import read_trace  # noqa: E402


def main():
    trace, out = sys.argv[1], sys.argv[2]
    title = sys.argv[3] if len(sys.argv) > 3 else trace
    pos_tol = float(sys.argv[4]) if len(sys.argv) > 4 else 0.005
    att_tol = float(sys.argv[5]) if len(sys.argv) > 5 else 2.0
    c = read_trace(trace)
    t = c["t"]
    fig, ax = plt.subplots(3, 2, figsize=(12, 9), sharex=True)
    fig.suptitle(title)

    a = ax[0][0]
    for k, colour in zip("xyz", ("tab:red", "tab:green", "tab:blue")):
        a.plot(t, c[k], color=colour, label=f"object {k}")
        a.plot(t, c["xc_" + k], color=colour, ls="--", lw=0.8, label=f"x_c {k}")
    a.set_ylabel("position [m]")
    a.legend(ncol=2, fontsize=7)
    a.grid(alpha=0.3)

    a = ax[0][1]
    for k, colour in zip("xyz", ("tab:red", "tab:green", "tab:blue")):
        a.plot(t, c["rx_" + k], color=colour, label=f"r_x,{k}")
    a.set_ylabel("attitude: components of r_x")
    a.legend(fontsize=7)
    a.grid(alpha=0.3)

    a = ax[1][0]
    a.semilogy(t, [max(v * 1e3, 1e-4) for v in c["position_error_m"]], color="k")
    a.axhline(pos_tol * 1e3, color="tab:orange", ls=":", label=f"{pos_tol * 1e3:g} mm")
    a.set_ylabel("|x - x_d| [mm]")
    a.legend(fontsize=7)
    a.grid(alpha=0.3, which="both")

    a = ax[1][1]
    a.semilogy(t, [max(v, 1e-4) for v in c["attitude_error_deg"]], color="k")
    a.axhline(att_tol, color="tab:orange", ls=":", label=f"{att_tol:g} deg")
    a.set_ylabel("angle(R, R_d) [deg]")
    a.legend(fontsize=7)
    a.grid(alpha=0.3, which="both")

    names = ("thumb", "finger 2", "finger 3")
    colours = ("tab:blue", "tab:orange", "tab:green")
    a = ax[2][0]
    for i, (name, colour) in enumerate(zip(names, colours), start=1):
        a.plot(t, [v * 1e3 for v in c[f"dr_{i}"]], color=colour, label=name)
    a.axhline(0, color="k", lw=0.6)
    a.set_ylabel("deformation dr [mm]")
    a.set_xlabel("time [s]")
    a.legend(fontsize=7)
    a.grid(alpha=0.3)

    a = ax[2][1]
    for i, (name, colour) in enumerate(zip(names, colours), start=1):
        a.plot(t, c[f"fn_{i}"], color=colour, label=f"f_n {name}")
        a.plot(t, c[f"ft_{i}"], color=colour, ls=":", lw=0.8, label=f"|f_t| {name}")
    a.set_ylabel("contact force [N]")
    a.set_xlabel("time [s]")
    a.legend(ncol=2, fontsize=7)
    a.grid(alpha=0.3)

    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main()
