# The second camera of the rigs: on the prism's +x side, level with it and behind the plate's
# plane (y = 0.06) as seen from the default camera, so the fig4 plate never comes between it and
# the prism; it sees face 2 (tags 0, 1) and the bottom face (tags 4, 5). Chosen among 9
# positions by running fig4 with it as the only camera: from (0.95, 0.25, 0.55) the tags give a
# pose on every frame of the first 18 s (the plate's outage lies within 3.4-6.9 s), on 71 % of
# the 60 s run. Otherwise the default camera's lens and timing.
name: side
intrinsics: {width: 640, height: 480, fx: 700.0, fy: 700.0, cx: 319.5, cy: 239.5}
distortion: {k1: 0.0, k2: 0.0, p1: 0.0, p2: 0.0, k3: 0.0}
clip: {near: 0.05, far: 10.0}
mount:
  pose:
    position: [0.95, 0.25, 0.55]
    look_at: [0.13, 0.50, 0.69]
    up: [0, 0, 1]
timing: {fps: 30.0, capture_offset_s: 0.0, latency_s: 0.0, exposure_s: 0.0}
realism: {noise_sigma: 0.0, blur_subframes: 1, seed: 1}
