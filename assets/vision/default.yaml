# Detector settings and pose gates of vfgrasp's camera loop (camera/vision/vision_pipeline.h).
# With the default camera (fx = 700 px) the prism's tags are 40-60 px wide, where quad detection
# on the half-resolution image (decimate 2) finds 95-100 % of them (bench vision) at half the
# cost of decimate 1. Every other value is the library default documented in
# camera/vision/pose_estimator.h and tag_detector.h.
detector:
  decimate: 2.0
  threads: 1
