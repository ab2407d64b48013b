#!/usr/bin/env python3
"""Measures what the light does to the tag detector in the loop: runs fig4 (no randomisation)
as a one-episode dataset under each lighting variant (vfgrasp dataset, every 3rd camera frame
labelled) and prints, per tag, how often it was detected correctly on the frames where it was
fully visible (facing the camera, in the image, unoccluded), and the loop's pose error on the
frames that had a pose.

Usage: experiments/lighting_study.py [--vfgrasp build/vfgrasp] [--out results/lighting_study]
                                     [--duration 60] [--every 3]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))

# The camera looks along (-0.36, 0.88, 0.55) in the world: a fill light travelling that way lights
# every face the camera sees, as a lamp beside the camera does.
FILL = '"scene.fill_light_direction=[-0.36, 0.88, 0.55]"'
VARIANTS = [
    ("key light only (the default before)", ['"scene.fill_light_intensity=0"']),
    ("key + fill 0.4 beside the camera", [FILL, '"scene.fill_light_intensity=0.4"']),
    ("key + fill 0.7 beside the camera", [FILL, '"scene.fill_light_intensity=0.7"']),
    ("key + fill 0.4, shadows", [FILL, '"scene.fill_light_intensity=0.4"', '"scene.shadows=true"']),
]


def percentile(values, q):
    if not values:
        return float("nan")
    values = sorted(values)
    return values[min(len(values) - 1, int(round(q * (len(values) - 1))))]


def measure(root):
    scene = os.path.join(root, "train", "000000")
    tags = json.load(open(os.path.join(scene, "scene_tags.json")))
    poses = json.load(open(os.path.join(scene, "scene_pose.json")))
    robot = json.load(open(os.path.join(scene, "scene_robot.json")))
    per_tag, late = {}, {}  # tag id -> (frames fully visible, detected correctly); late: t >= 7 s
    for image, frame in tags.items():
        for t in frame["tags"]:
            if not t["faces_camera"] or t["visible_fraction"] < 0.999 or t["in_frame_fraction"] < 1:
                continue
            for counts, wanted in ((per_tag, True), (late, robot[image]["t_capture_s"] >= 7.0)):
                if wanted:
                    seen, correct = counts.get(t["tag_id"], (0, 0))
                    counts[t["tag_id"]] = (seen + 1, correct + (t["outcome"] == "correct"))
    t_err = [p["translation_error_mm"] for p in poses.values() if p["available"]]
    r_err = [p["rotation_error_deg"] for p in poses.values() if p["available"]]
    return {
        "images": len(tags),
        "per_tag": per_tag,
        "late": late,
        "pose_frames": len(t_err),
        "t_median": statistics.median(t_err) if t_err else float("nan"),
        "t_p95": percentile(t_err, 0.95),
        "r_median": statistics.median(r_err) if r_err else float("nan"),
        "r_p95": percentile(r_err, 0.95),
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vfgrasp", default=os.path.join(HERE, "..", "build", "vfgrasp"))
    parser.add_argument("--out", default=os.path.join("results", "lighting_study"))
    parser.add_argument("--duration", type=float, default=60.0)
    parser.add_argument("--every", type=int, default=3)
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    results = []
    for k, (name, overrides) in enumerate(VARIANTS):
        config = os.path.join(os.path.abspath(args.out), f"variant_{k}.yaml")
        with open(config, "w") as f:
            f.write(f"name: lighting_{k}\nbase_scenario: {os.path.join(HERE, 'fig4.yaml')}\n"
                    f"episodes: 1\nduration_s: {args.duration}\n"
                    f"save_every_k_frames: {args.every}\n"
                    f"set: [\"output.video=false\"{''.join(', ' + o for o in overrides)}]\n")
        folder = os.path.join(args.out, f"variant_{k}")
        subprocess.run([args.vfgrasp, "dataset", config, "--out", folder, "--quiet", "--force"],
                       check=True)
        results.append((name, measure(folder)))
        print(f"{name}: done", file=sys.stderr)
    tag_ids = sorted({t for _, r in results for t in r["per_tag"]})
    print("Per tag: detected correctly / frames fully visible (from t = 7 s on in brackets).\n")
    print("| light | " + " | ".join(f"tag {t}" for t in tag_ids) +
          " | pose frames | pose error median / p95 [mm] | [deg] |")
    print("|---|" + "---|" * len(tag_ids) + "---|---|---|")
    for name, r in results:
        cells = []
        for t in tag_ids:
            seen, correct = r["per_tag"].get(t, (0, 0))
            late_seen, late_correct = r["late"].get(t, (0, 0))
            late_text = f" ({100 * late_correct / late_seen:.0f} % of {late_seen})" if late_seen else ""
            cells.append(f"{100 * correct / seen:.0f} % of {seen}{late_text}" if seen else "-")
        print(f"| {name} | " + " | ".join(cells) +
              f" | {r['pose_frames']}/{r['images']} | {r['t_median']:.2f} / {r['t_p95']:.2f} |"
              f" {r['r_median']:.3f} / {r['r_p95']:.3f} |")


if __name__ == "__main__":
    main()
