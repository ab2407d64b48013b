# Detector settings and pose gates of vfgrasp's camera loop (camera/vision/vision_pipeline.h).
# The prism's tags are 30-50 px wide in the default camera: quads are detected on the full image
# (decimate 1; at 2 many tags under 35 px are missed). Every other value is the library default
# documented in camera/vision/pose_estimator.h and tag_detector.h.
detector:
  decimate: 1.0
  threads: 1
