# vfgrasp_dataset: closed-loop episodes rendered and labelled in the BOP format, with the tag
# detector's outcomes, contacts and controller modes (README.md in this folder).
add_library(vfgrasp_dataset dataset_config.cc randomization.cc bop_format.cc frame_labeler.cc
  extra_labels.cc image_writer.cc scene_writer.cc dataset_folder.cc dataset_generator.cc)
target_link_libraries(vfgrasp_dataset PUBLIC vfgrasp_cosim vfgrasp_core nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt opencv_imgcodecs opencv_calib3d opencv_imgproc Threads::Threads)
vfgrasp_target_flags(vfgrasp_dataset)
