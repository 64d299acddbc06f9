add_library(oilc_sweeps
  threads.cc
  grid.cc
  progress.cc
  work_cost.cc
  sweep.cc
  merge.cc
  shard_files.cc
  region_merge.cc
  boundary.cc
  locus.cc
  region.cc
  validation.cc
  tune_run.cc
  noise_run.cc
  fit_run.cc)
target_link_libraries(oilc_sweeps PUBLIC oilc_io oilc_analysis nlohmann_json::nlohmann_json TBB::tbb)
target_sources(oilc_sweeps PRIVATE prelearn_build.cc)  # pre-learning, docs/prelearning.md
add_library(oilc::sweeps ALIAS oilc_sweeps)  # the name it has when installed (cmake/oilc_install.cmake)
