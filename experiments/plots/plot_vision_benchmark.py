#!/usr/bin/env python3
"""Figures from `vision.json` files written by the vision benchmark (vision_benchmark.h).

Usage: /usr/bin/python3 plot_vision_benchmark.py OUT_DIR LABEL=vision.json [LABEL=vision.json ...]
Writes OUT_DIR/vision_{detection_vs_size,occlusion,noise_blur,accuracy}.png.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(args):
    runs = []
    for arg in args:
        label, path = arg.split("=", 1)
        with open(path) as f:
            runs.append((label, json.load(f)))
    return runs


def detection_vs_size(runs, out):
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for label, j in runs:
        bins = [b for b in j["detection_vs_tag_size"] if b["tags"] > 0]
        centres = [0.5 * (b["min_px"] + min(b["max_px"], 2 * b["min_px"] + 10)) for b in bins]
        ax.plot(centres, [b["rate"] for b in bins], "o-", label=label)
    ax.set_xscale("log")
    ax.set_xlabel("tag size, sqrt(projected black-square area) [px]")
    ax.set_ylabel("detection rate")
    ax.set_ylim(-0.02, 1.02)
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "vision_detection_vs_size.png"), dpi=120)


def occlusion(runs, out):
    kinds = ["card", "disc", "border"]
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.5), sharey=True)
    for ax, kind in zip(axes, kinds):
        for label, j in runs:
            rows = [o for o in j["occlusion"] if o["kind"] == kind]
            f = [o["fraction"] for o in rows]
            ax.plot(f, [o["detected"] / o["trials"] for o in rows], "o-", label=f"{label}: detected")
            ax.plot(f, [o["accepted_alone"] / o["trials"] for o in rows], "s--",
                    label=f"{label}: accepted (tag alone)")
            ax.plot(f, [o["false_accepts_alone"] / o["trials"] for o in rows], "x:",
                    label=f"{label}: false accepts (tag alone)")
        ax.set_title(f"occluded by {kind}")
        ax.set_xlabel("occluded fraction of the tag")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("fraction of trials")
    axes[0].set_ylim(-0.02, 1.02)
    axes[-1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "vision_occlusion.png"), dpi=120)


def noise_blur(runs, out):
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.5))
    for ax, key, level, xlabel in [(axes[0], "noise", "sigma", "pixel noise sigma [grey levels]"),
                                   (axes[1], "blur", "length_px", "motion blur length [px]")]:
        twin = ax.twinx()
        for label, j in runs:
            rows = j[key]
            x = [r[level] for r in rows]
            ax.plot(x, [r["detection_rate"] for r in rows], "o-", label=f"{label}: detection")
            ax.plot(x, [r["accepted"] / max(r["images"], 1) for r in rows], "s--",
                    label=f"{label}: accepted")
            twin.plot(x, [r["p95_translation_error_mm"] for r in rows], "x:",
                      label=f"{label}: p95 error [mm]")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("rate")
        ax.set_ylim(-0.02, 1.05)
        twin.set_ylabel("p95 translation error [mm]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="lower left")
        twin.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "vision_noise_blur.png"), dpi=120)


def accuracy(runs, out):
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.5))
    for label, j in runs:
        d = j["per_distance"]
        z = [r["distance_m"] for r in d]
        axes[0].plot(z, [r["median_translation_error_mm"] for r in d], "o-", label=f"{label} median")
        axes[0].plot(z, [r["p95_translation_error_mm"] for r in d], "s--", label=f"{label} p95")
        axes[1].plot(z, [r["median_rotation_error_deg"] for r in d], "o-", label=f"{label} median")
        axes[1].plot(z, [r["p95_rotation_error_deg"] for r in d], "s--", label=f"{label} p95")
    axes[0].set_ylabel("translation error of X_CO [mm]")
    axes[1].set_ylabel("rotation error of X_CO [deg]")
    for ax in axes:
        ax.set_xlabel("distance of the object origin [m]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "vision_accuracy.png"), dpi=120)


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        sys.exit(2)
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    runs = load(sys.argv[2:])
    detection_vs_size(runs, out)
    occlusion(runs, out)
    noise_blur(runs, out)
    accuracy(runs, out)


if __name__ == "__main__":
    main()
