# vfgrasp_dataset: closed-loop episodes rendered and labelled in the BOP format, with the tag
# detector's outcomes, contacts and controller modes (README.md in this folder).
add_library(vfgrasp_dataset dataset_config.cc randomization.cc bop_format.cc frame_labeler.cc
  extra_labels.cc image_writer.cc scene_writer.cc dataset_generator.cc)
target_link_libraries(vfgrasp_dataset PUBLIC vfgrasp_cosim vfgrasp_core nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt opencv_imgcodecs opencv_calib3d opencv_imgproc Threads::Threads)
vfgrasp_target_flags(vfgrasp_dataset)

# The `vfgrasp dataset` and `vfgrasp bench dataset` commands: the CLI layer (staging folder,
# progress line), kept out of the library so that it does not depend on src/app.
add_library(vfgrasp_dataset_command dataset_command.cc)
target_link_libraries(vfgrasp_dataset_command PUBLIC vfgrasp_dataset PRIVATE vfgrasp_app fmt::fmt
  nlohmann_json::nlohmann_json)
vfgrasp_target_flags(vfgrasp_dataset_command)

add_executable(scratch_bench /tmp/scratch/bench.cc)
target_link_libraries(scratch_bench PRIVATE vfgrasp_cosim opencv_imgcodecs)
add_executable(scratch_dataset /tmp/scratch/dataset_main.cc)
target_link_libraries(scratch_dataset PRIVATE vfgrasp_dataset_command)
add_executable(scratch_label /tmp/scratch/label_bench.cc)
target_link_libraries(scratch_label PRIVATE vfgrasp_dataset)
add_executable(scratch_render /tmp/scratch/render_bench.cc)
target_link_libraries(scratch_render PRIVATE vfgrasp_cosim)
