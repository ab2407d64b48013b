#!/usr/bin/env python3
"""A contact sheet of a vfgrasp BOP dataset: for a few frames, the RGB image with the outline of
mask_visib (cyan) and of the model's full silhouette `mask` (white, dashed where hidden), each
tag's true corners coloured by its detector outcome, and a caption with visib_fract, the pose
outcome and the controller's mode; a row of depth images below (blank: no surface; colours clipped at 2 m).
Usage: dataset_preview.py DATASET_DIR out.png [frames] (frames default 6, spread over scenes)
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

OUTCOME_COLOURS = {
    "correct": "#2ca02c",
    "corrupted": "#ff7f0e",
    "wrong": "#d62728",
    "missed": "#9467bd",
    "not_visible": "#7f7f7f",
}


def load(path):
    with open(path) as f:
        return json.load(f)


def pick_frames(root, n):
    """(scene folder, image id) pairs spread evenly over the scenes and their images."""
    split = load(os.path.join(root, "vfgrasp_dataset.json"))["split"]
    scenes = sorted(os.listdir(os.path.join(root, split)))
    picks = []
    for i in range(n):
        scene = os.path.join(root, split, scenes[(i * len(scenes)) // n])
        ids = sorted(int(k) for k in load(os.path.join(scene, "scene_gt.json")))
        picks.append((scene, ids[((2 * i + 1) * len(ids)) // (2 * n) % len(ids)]))
    return picks


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    root, out = sys.argv[1], sys.argv[2]
    n = int(sys.argv[3]) if len(sys.argv) > 3 else 6
    scale = load(os.path.join(root, "camera.json"))["depth_scale"]
    picks = pick_frames(root, n)
    fig, axes = plt.subplots(2, n, figsize=(3.2 * n, 5.0), gridspec_kw={"height_ratios": [1, 1]})
    for col, (scene, im) in enumerate(picks):
        key = str(im)
        info = load(os.path.join(scene, "scene_gt_info.json"))[key][0]
        tags = load(os.path.join(scene, "scene_tags.json"))[key]
        pose = load(os.path.join(scene, "scene_pose.json"))[key]
        robot = load(os.path.join(scene, "scene_robot.json"))[key]
        rgb = mpimg.imread(os.path.join(scene, "rgb", f"{im:06d}.png"))
        mask = mpimg.imread(os.path.join(scene, "mask", f"{im:06d}_000000.png"))
        visib = mpimg.imread(os.path.join(scene, "mask_visib", f"{im:06d}_000000.png"))
        depth = mpimg.imread(os.path.join(scene, "depth", f"{im:06d}.png"))  # /65535 by matplotlib

        ax = axes[0, col]
        ax.imshow(rgb)
        ax.contour(mask, levels=[0.5], colors="white", linewidths=0.8, linestyles="dashed")
        if visib.max() > 0:
            ax.contour(visib, levels=[0.5], colors="cyan", linewidths=1.0)
        for t in tags["tags"]:
            if t["corners_px"] is None:
                continue
            xs = [c[0] for c in t["corners_px"]] + [t["corners_px"][0][0]]
            ys = [c[1] for c in t["corners_px"]] + [t["corners_px"][0][1]]
            ax.plot(xs, ys, color=OUTCOME_COLOURS.get(t["outcome"], "black"), linewidth=1.2)
        ax.set_title(
            f"{os.path.basename(scene)}/{im:06d}  t={robot['t_capture_s']:.2f} s\n"
            f"visib {info['visib_fract']:.2f}  pose {pose['outcome']}  mode {robot['mode']}",
            fontsize=8)
        ax.set_axis_off()

        ax = axes[1, col]
        depth_m = depth * 65535.0 * scale / 1000.0
        valid = depth_m[depth_m > 0]
        lo, hi = (float(valid.min()), float(min(valid.max(), 2.0))) if valid.size else (0.0, 1.0)
        depth_m[depth_m <= 0] = float("nan")  # no surface: left blank
        shown = ax.imshow(depth_m, cmap="viridis", vmin=lo, vmax=hi)
        ax.set_axis_off()
        if col == n - 1:
            fig.colorbar(shown, ax=ax, fraction=0.046, pad=0.02, label="depth [m]")
    handles = [Line2D([0], [0], color=c, label=f"tag {k}") for k, c in OUTCOME_COLOURS.items()]
    handles += [Line2D([0], [0], color="cyan", label="mask_visib"),
                Line2D([0], [0], color="white", linestyle="dashed", label="mask (full)")]
    legend = fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=8,
                        facecolor="#dddddd")
    legend.get_frame().set_edgecolor("none")
    name = load(os.path.join(root, "vfgrasp_dataset.json"))["name"]
    fig.suptitle(f"{name}: RGB with tag outcomes and masks; "
                 "depth", fontsize=10)
    fig.tight_layout(rect=(0, 0.05, 1, 0.96))
    fig.savefig(out, dpi=75)


if __name__ == "__main__":
    main()
