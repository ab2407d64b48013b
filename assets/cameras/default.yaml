# The default camera: fixed in the world below the prism's -y end, looking up at it, so that the
# end-cap tag (6), the bottom face's tag (4) and face 2's near tag (0) stay in view while the
# hand-arm reconfigures during the paper's grasp-and-move, with the fingertips in view too.
# Chosen by a search over 192 viewpoints (16 azimuths x 6 elevations x 2 distances) at 12
# instants of paper_ground_truth: most viewpoints lose every tag to the arm or the 0.5 m palm
# disc at some point; this one kept >= 2 tags at least 90 % visible throughout.
# 640x480 (fx = 700 px: 49 deg across, the tags 30-50 px wide), 30 fps, no distortion, no noise,
# no latency.
name: default
intrinsics: {width: 640, height: 480, fx: 700.0, fy: 700.0, cx: 319.5, cy: 239.5}
distortion: {k1: 0.0, k2: 0.0, p1: 0.0, p2: 0.0, k3: 0.0}
clip: {near: 0.05, far: 10.0}
mount:
  pose:
    position: [0.49, -0.38, 0.14]
    look_at: [0.13, 0.50, 0.69]
    up: [0, 0, 1]
timing: {fps: 30.0, capture_offset_s: 0.0, latency_s: 0.0, exposure_s: 0.0}
realism: {noise_sigma: 0.0, blur_subframes: 1, seed: 1}
