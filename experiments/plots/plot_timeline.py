#!/usr/bin/env python3
"""timeline.png of one vfgrasp run with a camera, laid out like the paper's Fig. 4: x-position
and attitude (components of the x axis r_x) of the real object and of the virtual frame against
time, an Available / Unavailable band and a Control Target row; the quantity under control is
drawn solid, the other dashed. `vfgrasp run` calls it for every scenario with a camera (fig4's
is the paper's Fig. 4). Usage: plot_timeline.py trace.csv out.png [title] [x_d_x]
[r_xd_x,r_xd_y,r_xd_z]
"""
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from trace_io import read_trace  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

MODE_OBJECT, MODE_VIRTUAL, MODE_STALE, MODE_GRASP = 0, 1, 2, 3


def masked(values, keep):
    return [v if k else math.nan for v, k in zip(values, keep)]


def spans(t, flags):
    """(start, end) of the runs where flags is true."""
    out, start = [], None
    for i, f in enumerate(flags):
        if f and start is None:
            start = t[i]
        if not f and start is not None:
            out.append((start, t[i]))
            start = None
    if start is not None:
        out.append((start, t[-1]))
    return out


def main():
    trace, out = sys.argv[1], sys.argv[2]
    title = sys.argv[3] if len(sys.argv) > 3 else trace
    x_d = float(sys.argv[4]) if len(sys.argv) > 4 else 0.100
    r_xd = [float(v) for v in sys.argv[5].split(",")] if len(sys.argv) > 5 else [0.88, 0.34, 0.32]
    c = read_trace(trace)
    t = c["t"]
    mode = [int(m) for m in c["mode"]]
    on_object = [m in (MODE_OBJECT, MODE_STALE) for m in mode]
    on_virtual = [m == MODE_VIRTUAL for m in mode]
    # A segment is drawn solid when it is controlled, dashed otherwise; overlap one sample so
    # that the pieces join.
    def grow(flags):
        return [f or (i > 0 and flags[i - 1]) or (i + 1 < len(flags) and flags[i + 1])
                for i, f in enumerate(flags)]

    fig = plt.figure(figsize=(11, 8))
    gs = fig.add_gridspec(4, 1, height_ratios=[3, 3, 0.45, 0.45], hspace=0.12)
    ax_pos = fig.add_subplot(gs[0])
    ax_att = fig.add_subplot(gs[1], sharex=ax_pos)
    ax_av = fig.add_subplot(gs[2], sharex=ax_pos)
    ax_ct = fig.add_subplot(gs[3], sharex=ax_pos)
    fig.suptitle(f"{title}: transient responses of the real object and the virtual frame")

    obj, vir = "tab:blue", "tab:orange"
    ax_pos.plot(t, masked(c["x"], grow(on_object)), color=obj, lw=2, label="object x (controlled)")
    ax_pos.plot(t, masked(c["x"], [not f for f in on_object]), color=obj, lw=1, ls="--",
                label="object x")
    ax_pos.plot(t, masked(c["xc_x"], grow(on_virtual)), color=vir, lw=2,
                label="virtual frame x_c (controlled)")
    ax_pos.plot(t, masked(c["xc_x"], [not f for f in on_virtual]), color=vir, lw=1, ls="--",
                label="virtual frame x_c")
    ax_pos.axhline(x_d, color="k", lw=0.8, ls=":", label="x_d")
    ax_pos.plot(t, masked(c["xdvir_x"], on_virtual), color=vir, lw=0.8, ls=":", label="x_d,vir")
    ax_pos.set_ylabel("x-position [m]")
    ax_pos.legend(ncol=3, fontsize=7, loc="upper right")
    ax_pos.grid(alpha=0.3)

    colours = ("tab:red", "tab:green", "tab:purple")
    for k, colour in zip("xyz", colours):
        ax_att.plot(t, masked(c["rx_" + k], grow(on_object)), color=colour, lw=2)
        ax_att.plot(t, masked(c["rx_" + k], [not f for f in on_object]), color=colour, lw=1, ls="--")
        ax_att.plot(t, masked(c["rvir_x_" + k], grow(on_virtual)), color=colour, lw=2, alpha=0.55)
        ax_att.plot(t, masked(c["rvir_x_" + k], [not f for f in on_virtual]), color=colour, lw=1,
                    ls=(0, (1, 2)), alpha=0.55)
    for value, colour in zip(r_xd, colours):
        ax_att.axhline(value, color=colour, lw=0.6, ls=":")
    ax_att.set_ylabel("attitude: r_x\n(object dark, virtual light)")
    ax_att.legend(handles=[Patch(color=col, label=f"r_x,{k}") for k, col in zip("xyz", colours)],
                  ncol=3, fontsize=7, loc="lower right")
    ax_att.grid(alpha=0.3)

    avail = [a > 0.5 for a in c["available"]]
    for t0, t1 in spans(t, avail):
        ax_av.axvspan(t0, t1, color="tab:green", alpha=0.6)
    for t0, t1 in spans(t, [not a for a in avail]):
        ax_av.axvspan(t0, t1, color="tab:red", alpha=0.6)
    ax_av.set_yticks([])
    ax_av.set_ylabel("vision", rotation=0, ha="right", va="center")
    ax_av.legend(handles=[Patch(color="tab:green", alpha=0.6, label="Available"),
                          Patch(color="tab:red", alpha=0.6, label="Unavailable")],
                 ncol=2, fontsize=7, loc="upper right")

    names = {MODE_OBJECT: ("object", obj), MODE_VIRTUAL: ("virtual frame", vir),
             MODE_STALE: ("stale object", "tab:gray"), MODE_GRASP: ("grasp only", "lightgray")}
    for m, (name, colour) in names.items():
        for t0, t1 in spans(t, [x == m for x in mode]):
            ax_ct.axvspan(t0, t1, color=colour, alpha=0.7)
    ax_ct.set_yticks([])
    ax_ct.set_ylabel("control\ntarget", rotation=0, ha="right", va="center")
    present = sorted(set(mode))
    ax_ct.legend(handles=[Patch(color=names[m][1], alpha=0.7, label=names[m][0]) for m in present],
                 ncol=len(present), fontsize=7, loc="upper right")
    ax_ct.set_xlabel("time [s]")
    for a in (ax_pos, ax_att, ax_av):
        plt.setp(a.get_xticklabels(), visible=False)
    fig.savefig(out, dpi=110, bbox_inches="tight")


if __name__ == "__main__":
    main()
