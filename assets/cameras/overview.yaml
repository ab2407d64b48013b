# The overview camera of the rigs: far back and high, a wide lens, the whole scene in view (the
# hand-arm from its base, the prism, the occluders' paths, the other cameras). Record only: its
# images go to camera.mp4 (with the estimating cameras' view frusta) and datasets, never to the
# controller.
name: overview
intrinsics: {width: 640, height: 480, fx: 380.0, fy: 380.0, cx: 319.5, cy: 239.5}
distortion: {k1: 0.0, k2: 0.0, p1: 0.0, p2: 0.0, k3: 0.0}
clip: {near: 0.05, far: 20.0}
mount:
  pose:
    position: [2.9, -2.2, 2.1]
    look_at: [0.35, 0.35, 0.75]
    up: [0, 0, 1]
timing: {fps: 30.0, capture_offset_s: 0.0, latency_s: 0.0, exposure_s: 0.0}
realism: {noise_sigma: 0.0, blur_subframes: 1, seed: 1}
