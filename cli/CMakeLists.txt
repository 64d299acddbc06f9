add_executable(oilc main.cc simulate_command.cc analysis_commands.cc fit_command.cc model_options.cc sweep_commands.cc)
target_link_libraries(oilc PRIVATE oilc_all CLI11::CLI11)
set_target_properties(oilc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_definitions(oilc PRIVATE OILC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
