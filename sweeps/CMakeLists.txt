add_library(oilc_sweeps
  atomic_file.cc
  threads.cc
  grid.cc
  progress.cc
  model_json.cc
  sweep.cc
  merge.cc
  boundary.cc
  locus.cc
  region.cc)
target_link_libraries(oilc_sweeps PUBLIC oilc_analysis nlohmann_json::nlohmann_json TBB::tbb)
