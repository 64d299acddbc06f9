add_library(oilc_sweeps atomic_file.cc)
target_link_libraries(oilc_sweeps PUBLIC oilc_model)
