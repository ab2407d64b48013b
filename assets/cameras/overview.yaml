# The overview camera of the rigs: back, high and with a wide lens, so that the hand, the prism,
# the fig4 plate and the estimating cameras (their view frusta, drawn into camera.mp4) are in
# view together. Record only: rendered for the video, never a measurement.
name: overview
intrinsics: {width: 640, height: 480, fx: 380.0, fy: 380.0, cx: 319.5, cy: 239.5}
distortion: {k1: 0.0, k2: 0.0, p1: 0.0, p2: 0.0, k3: 0.0}
clip: {near: 0.05, far: 20.0}
mount:
  pose:
    position: [1.3, -0.7, 1.3]
    look_at: [0.3, 0.3, 0.65]
    up: [0, 0, 1]
timing: {fps: 30.0, capture_offset_s: 0.0, latency_s: 0.0, exposure_s: 0.0}
realism: {noise_sigma: 0.0, blur_subframes: 1, seed: 1}
