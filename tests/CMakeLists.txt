include(GoogleTest)
# One line per test file, beside nothing else: oilc_test(NAME SOURCE LIBS...).
function(oilc_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE oilc_all GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

oilc_test(trajectory_test trajectory_test.cc)
oilc_test(step_plan_test step_plan_test.cc)
oilc_test(learner_test learner_test.cc allocation_counter.cc)
oilc_test(simulator_test simulator_test.cc)
oilc_test(parameters_test parameters_test.cc)
