# The multi-body humanoid plant (docs/humanoid.md): a URDF robot in DART, its whole-body torque
# controller, the mass table of its model errors, and the closed loop of model/ run on it.
# It depends on model/ alone (and DART); the analysis never sees it.
add_library(oilc_humanoid
  nnls.cc
  robot.cc
  mass_table.cc
  foot_schedule.cc
  whole_body_controller.cc
  humanoid_plant.cc
  humanoid_config.cc
  humanoid_simulation.cc)
target_link_libraries(oilc_humanoid PUBLIC oilc_model dart dart-utils-urdf nlohmann_json::nlohmann_json PRIVATE yaml-cpp)
