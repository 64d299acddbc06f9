add_library(oilc_sweeps
  threads.cc
  grid.cc
  progress.cc
  sweep.cc
  merge.cc
  boundary.cc
  locus.cc
  region.cc)
target_link_libraries(oilc_sweeps PUBLIC oilc_io oilc_analysis nlohmann_json::nlohmann_json TBB::tbb)
add_library(oilc::sweeps ALIAS oilc_sweeps)  # the name it has when installed (cmake/oilc_install.cmake)
