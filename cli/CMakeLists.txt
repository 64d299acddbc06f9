add_executable(oilc main.cc model_options.cc
  simulate_command.cc eig_command.cc fixed_point_command.cc check_command.cc robust_command.cc fit_command.cc
  claims_command.cc report_command.cc bench_command.cc tune_command.cc
  sweep_command.cc merge_command.cc locus_command.cc boundary_command.cc region_command.cc
  noise_command.cc frequency_command.cc)
target_sources(oilc PRIVATE prelearn_command.cc validate_command.cc)
target_link_libraries(oilc PRIVATE oilc_all CLI11::CLI11)
set_target_properties(oilc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_definitions(oilc PRIVATE OILC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
