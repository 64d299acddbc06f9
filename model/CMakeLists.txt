add_library(oilc_model
  errors.cc
  trajectory.cc
  step_plan.cc
  learner.cc
  plant.cc
  simulator.cc
  parameters.cc
  prelearn.cc
  prelearn_config.cc)
target_include_directories(oilc_model PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(oilc_model PUBLIC Eigen3::Eigen PRIVATE yaml-cpp nlohmann_json::nlohmann_json)
