# vfgrasp_sweep: sweeps over conditions (grid x seeded random), parallel resumable runs of
# episodes as child processes, shards, results.csv.
add_library(vfgrasp_sweep sweep_config.cc sweep_runner.cc sweep_results.cc)
target_link_libraries(vfgrasp_sweep PUBLIC vfgrasp_cosim vfgrasp_core
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json Threads::Threads)
vfgrasp_target_flags(vfgrasp_sweep)
