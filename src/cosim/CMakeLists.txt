# vfgrasp_cosim: scenarios and the multi-rate loop wiring sim -> (camera -> estimate) -> control.
add_library(vfgrasp_cosim scenario.cc trace.cc episode.cc summary_json.cc keyframes.cc
  camera_setup.cc object_tags.cc scene_builder.cc camera_rig.cc pose_fusion.cc camera_video.cc outage_tracker.cc grasp_checks.cc
  measurement_gate.cc trace_row.cc camera_scene.cc camera_view.cc roi_planner.cc
  estimator.cc apriltag_estimator.cc oracle_estimator.cc)
target_link_libraries(vfgrasp_cosim PUBLIC vfgrasp_sim vfgrasp_control vfgrasp_model vfgrasp_core
  vfgrasp_camera vfgrasp_camera_render vfgrasp_camera_vision
  nlohmann_json::nlohmann_json PRIVATE fmt::fmt opencv_videoio opencv_calib3d)
vfgrasp_target_flags(vfgrasp_cosim)
