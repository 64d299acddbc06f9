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
oilc_test(lifted_model_test lifted_model_test.cc)
oilc_test(characteristic_polynomial_test characteristic_polynomial_test.cc)
oilc_test(fixed_point_test fixed_point_test.cc)
oilc_test(thesis_claims_test thesis_claims_test.cc)
oilc_test(cli_test cli_test.cc)
target_compile_definitions(cli_test PRIVATE OILC_BINARY="$<TARGET_FILE:oilc>" OILC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(cli_test oilc)
oilc_test(sweeps_test sweeps_test.cc)

# The main job end to end: data from oilc report, figures and index.html from the Python script.
add_test(NAME report_renders
         COMMAND ${CMAKE_COMMAND} -E env bash ${CMAKE_SOURCE_DIR}/tests/report_renders.sh
                 $<TARGET_FILE:oilc> ${CMAKE_SOURCE_DIR}/reports/make_report.py ${CMAKE_BINARY_DIR}/report_test)
set_tests_properties(report_renders PROPERTIES LABELS report TIMEOUT 1500)  # about 8 min under ASan
oilc_test(tuning_fit_test tuning_fit_test.cc)
oilc_test(mismatch_model_test mismatch_model_test.cc)
oilc_test(robustness_test robustness_test.cc)
oilc_test(mismatch_polynomial_test mismatch_polynomial_test.cc)
oilc_test(log_fit_test log_fit_test.cc)
oilc_test(verdict_test verdict_test.cc)
oilc_test(second_route_test second_route_test.cc)
oilc_test(prelearn_test prelearn_test.cc)
