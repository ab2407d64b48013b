# The third camera of the rigs: high above the default camera's side, looking down over the
# plate's top edge (z = 0.81) at the prism; it sees the end cap (tag 6) and the tops of faces 2
# and 3. Run as fig4's only camera it gives a pose on 345 of 361 frames of the first 12 s (the
# plate's top edge grazes its view 3.8-4.4 s). Otherwise the default camera's lens and timing.
name: top
intrinsics: {width: 640, height: 480, fx: 700.0, fy: 700.0, cx: 319.5, cy: 239.5}
distortion: {k1: 0.0, k2: 0.0, p1: 0.0, p2: 0.0, k3: 0.0}
clip: {near: 0.05, far: 10.0}
mount:
  pose:
    position: [0.30, -0.30, 1.40]
    look_at: [0.13, 0.50, 0.69]
    up: [0, 0, 1]
timing: {fps: 30.0, capture_offset_s: 0.0, latency_s: 0.0, exposure_s: 0.0}
realism: {noise_sigma: 0.0, blur_subframes: 1, seed: 1}
