add_library(oilc_model
  errors.cc
  trajectory.cc
  step_plan.cc
  learner.cc
  plant.cc
  simulator.cc
  choice_names.cc
  parameter_spec.cc
  option_table.cc
  parameters.cc
  simulation_config.cc
  yaml_document.cc)
target_include_directories(oilc_model PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}> $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)
target_link_libraries(oilc_model PUBLIC Eigen3::Eigen PRIVATE yaml-cpp)
target_sources(oilc_model PRIVATE prelearn.cc prelearn_config.cc)  # pre-learning, docs/prelearning.md
target_link_libraries(oilc_model PRIVATE nlohmann_json::nlohmann_json)
add_library(oilc::model ALIAS oilc_model)  # the name it has when installed (cmake/oilc_install.cmake)
