#!/usr/bin/python3
"""The region of interest of one loop frame (README figure): left, the whole image that
`vfgrasp.render` gives at the frame's capture time with the loop's region outlined; right, what
the loop rendered and the detector searched (the region on a flat grey canvas). Checks that the
region's pixels are the whole image's, byte for byte.

Run it:  PYTHONPATH=build/python /usr/bin/python3 experiments/python/roi_figure.py \
             [--scenario experiments/fig4.yaml] [--at 20] [--out experiments/figures/roi_frame.png]
"""
import argparse

import cv2
import numpy as np

import vfgrasp


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenario", default="experiments/fig4.yaml")
    p.add_argument("--at", type=float, default=20.0, help="simulated time of the frame [s]")
    p.add_argument("--out", default="experiments/figures/roi_frame.png")
    a = p.parse_args()
    sc = vfgrasp.load_scenario(a.scenario)
    ep = vfgrasp.Episode(sc, regions=True)  # capture regions of interest, as `vfgrasp run` does
    ep.step_until(a.at)
    frame = ep.frame
    x, y, w, h = frame.region
    whole = vfgrasp.render(sc, frame.t_capture)["bgr"]
    if not np.array_equal(whole[y:y + h, x:x + w], frame.bgr):
        raise SystemExit("the loop's region differs from the whole image there")
    outlined = whole.copy()
    cv2.rectangle(outlined, (x, y), (x + w - 1, y + h - 1), (0, 0, 255), 2)
    canvas = np.full_like(whole, 128)
    canvas[y:y + h, x:x + w] = frame.bgr
    cv2.imwrite(a.out, np.hstack([outlined, canvas]))
    share = w * h / (whole.shape[0] * whole.shape[1])
    print(f"frame {frame.index} ({frame.extent}, {frame.whole_reason}): region {w}x{h} at ({x}, {y}), "
          f"{100 * share:.0f} % of the image; wrote {a.out}")


if __name__ == "__main__":
    main()
