# vfgrasp_camera_vision: image -> AprilTag detections -> object pose, with an honest
# "unavailable"; plus the benchmark behind `vfgrasp bench vision`. The apriltag C library is a
# private dependency: no public header includes it.
add_library(vfgrasp_camera_vision
  tag_detector.cc
  tag_verifier.cc
  pose_estimator_config.cc
  pose_estimator.cc
  multi_view_pose.cc
  pose_gates.cc
  vision_pipeline.cc
  vision_benchmark.cc
)
target_link_libraries(vfgrasp_camera_vision
  PUBLIC vfgrasp_camera opencv_core opencv_imgproc opencv_calib3d nlohmann_json::nlohmann_json
  PRIVATE apriltag::apriltag fmt::fmt)
vfgrasp_target_flags(vfgrasp_camera_vision)
