add_executable(oilc main.cc simulate_command.cc analysis_commands.cc model_options.cc)
target_link_libraries(oilc PRIVATE oilc_all CLI11::CLI11)
set_target_properties(oilc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
