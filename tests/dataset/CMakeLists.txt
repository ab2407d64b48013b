vfgrasp_add_test(dataset_test
  SOURCES bop_format_test.cc dataset_config_test.cc randomization_test.cc frame_labeler_test.cc
    dataset_generator_test.cc
  LIBS vfgrasp_app vfgrasp_dataset opencv_imgcodecs opencv_imgproc nlohmann_json::nlohmann_json fmt::fmt)
