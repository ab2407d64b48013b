vfgrasp_add_test(cosim_test
  SOURCES scenario_test.cc episode_test.cc trace_test.cc scene_builder_test.cc keyframes_test.cc
    vision_loop_test.cc episode_stepping_test.cc summary_json_test.cc golden_trace_test.cc
    roi_planner_test.cc roi_equivalence_test.cc camera_rigs_test.cc
    auto_exposure_loop_test.cc scenario_cache_test.cc mesh_look_test.cc object_frames_test.cc
    object_tags_test.cc
  LIBS vfgrasp_cosim)
