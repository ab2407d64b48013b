#!/usr/bin/python3
"""The figures the README gives for a vfgrasp BOP dataset, read from its files.

    /usr/bin/python3 experiments/plots/dataset_stats.py results/vfgrasp_prism

Prints: frames, episodes that kept the grasp, visib_fract (median, 10th percentile, fully
hidden), frames truncated by the border, tag detector outcomes, pose outcomes, controller modes,
and the images per camera of a rig.
"""
import collections
import json
import os
import sys


def load(path):
    with open(path) as f:
        return json.load(f)


def percentile(values, q):
    v = sorted(values)
    if not v:
        return float("nan")
    k = (len(v) - 1) * q / 100.0
    lo = int(k)
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (v[hi] - v[lo]) * (k - lo)


def main():
    root = sys.argv[1]
    manifest = load(os.path.join(root, "vfgrasp_dataset.json"))
    split = manifest.get("split", "train")
    visib = []
    tags, detections, poses, modes, cameras = (collections.Counter() for _ in range(5))
    kept = 0
    for e in manifest["episodes"]:
        scene = os.path.join(root, split, f"{e['scene_id']:06d}")
        kept += bool(load(os.path.join(scene, "scene_episode.json")).get("grasp_kept"))
        for info in load(os.path.join(scene, "scene_gt_info.json")).values():
            visib.append(info[0]["visib_fract"])
        for entry in load(os.path.join(scene, "scene_tags.json")).values():
            for t in entry["tags"]:
                tags[t["outcome"]] += 1
            for d in entry["detections"]:
                detections[d["outcome"]] += 1
        for p in load(os.path.join(scene, "scene_pose.json")).values():
            poses[p["outcome"]] += 1
        for r in load(os.path.join(scene, "scene_robot.json")).values():
            modes[r["mode"]] += 1
            cameras[r.get("camera", "camera")] += 1
    n = len(visib)
    print(f"{n} frames, {len(manifest['episodes'])} episodes, {kept} kept the grasp")
    print(f"visib_fract median {percentile(visib, 50):.2f}, 10 % below "
          f"{percentile(visib, 10):.2f}, {sum(v == 0 for v in visib)} fully hidden")
    print(f"truncated by the border: {manifest.get('truncated_images', 0)} "
          f"({100.0 * manifest.get('truncated_images', 0) / max(n, 1):.0f} %)")
    print("tags (per layout tag and frame):", dict(tags))
    print("detections:", dict(detections))
    print("poses:", dict(poses))
    print("modes:", dict(modes))
    print("cameras:", dict(cameras))


if __name__ == "__main__":
    main()
