#!/usr/bin/python3
"""Frames of a run's camera.mp4 at given times, side by side (or stacked) with a title each.

    /usr/bin/python3 experiments/plots/video_frames.py results/fig4/camera.mp4 \\
        --at 2 3.3 7.1 --title "t = 2 s" "the plate slides in" "seen again" \\
        --out experiments/figures/fig4_camera.png [--stack]

The video's frame i shows the capture at i / fps (the first camera's rate).
"""
import argparse

import cv2
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def frame_at(video, t_s):
    fps = video.get(cv2.CAP_PROP_FPS)
    video.set(cv2.CAP_PROP_POS_FRAMES, round(t_s * fps))
    ok, bgr = video.read()
    if not ok:
        raise SystemExit(f"no frame at t = {t_s} s")
    return cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("video")
    ap.add_argument("--at", type=float, nargs="+", required=True, help="times [s]")
    ap.add_argument("--title", nargs="*", default=[], help="one per time (default: the time)")
    ap.add_argument("--out", required=True)
    ap.add_argument("--stack", action="store_true", help="one frame per row")
    args = ap.parse_args()
    video = cv2.VideoCapture(args.video)
    if not video.isOpened():
        raise SystemExit(f"{args.video}: cannot be read")
    frames = [frame_at(video, t) for t in args.at]
    n = len(frames)
    h, w = frames[0].shape[:2]
    rows, cols = (n, 1) if args.stack else (1, n)
    frame_w = 4.0 * w / 640  # inches: a 640-pixel tile is 4 in wide
    frame_h = frame_w * h / w
    fig, axes = plt.subplots(rows, cols, figsize=(cols * frame_w, rows * (frame_h + 0.35)),
                             squeeze=False)
    for i, (ax, img) in enumerate(zip(axes.flat, frames)):
        ax.imshow(img)
        ax.set_title(args.title[i] if i < len(args.title) else f"t = {args.at[i]:g} s", fontsize=9)
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)


if __name__ == "__main__":
    main()
