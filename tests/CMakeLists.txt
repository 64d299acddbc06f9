include(GoogleTest)
# oilc_test(NAME SOURCE... LIBS MODULE...): a test executable NAME built from the SOURCE files
# and linked against the library MODULEs it tests (and what they depend on) only, never all
# of oilc, so that the build enforces the layering model <- analysis <- io <- sweeps <- reports
# <- cli: a test that reaches past its module's dependencies does not link.
function(oilc_test name)
  cmake_parse_arguments(PARSE_ARGV 1 T "" "" "LIBS")
  if(NOT T_LIBS)
    message(FATAL_ERROR "oilc_test(${name}): name the modules it tests with LIBS")
  endif()
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

oilc_test(trajectory_test trajectory_test.cc LIBS oilc_model)
oilc_test(step_plan_test step_plan_test.cc LIBS oilc_model)
oilc_test(learner_test learner_test.cc allocation_counter.cc LIBS oilc_model)
oilc_test(simulator_test simulator_test.cc LIBS oilc_model)
oilc_test(parameters_test parameters_test.cc LIBS oilc_io)  # both key tables: simulate's and a gains file's
oilc_test(lifted_model_test lifted_model_test.cc LIBS oilc_analysis)
oilc_test(characteristic_polynomial_test characteristic_polynomial_test.cc LIBS oilc_analysis)
oilc_test(fixed_point_test fixed_point_test.cc LIBS oilc_analysis)
oilc_test(thesis_claims_test thesis_claims_test.cc LIBS oilc_reports)
oilc_test(cli_test cli_test.cc LIBS oilc_bench)
target_compile_definitions(cli_test PRIVATE OILC_BINARY="$<TARGET_FILE:oilc>" OILC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(cli_test oilc)
oilc_test(sweeps_test sweeps_test.cc LIBS oilc_sweeps)
oilc_test(learning_rate_test learning_rate_test.cc LIBS oilc_analysis)
# The humanoid (docs/humanoid.md): the solver, the foot schedule, the mass table, the robot's
# loading and its keys everywhere; its walks in DART in the Release suite only (DART itself is
# not instrumented, and under the sanitizers one walk of our controller takes minutes).
oilc_test(humanoid_test humanoid_test.cc LIBS oilc_humanoid)
if(NOT OILC_SANITIZE)
  oilc_test(humanoid_walk_test humanoid_walk_test.cc LIBS oilc_humanoid)
endif()

# The main job end to end: data from oilc report, figures and index.html from the Python script.
# The Release suite only: under the sanitizers it took 11 of the CI's 48 minutes, and what it
# computes goes through library functions whose own tests do run there (claims, noise, Pareto,
# Q-filter, frequency and pre-learning sections). COST makes ctest -j start it first, where a fresh
# clone (no CTestCostData.txt) would otherwise run it last and alone.
if(NOT OILC_SANITIZE)
  add_test(NAME report_renders
           COMMAND ${CMAKE_COMMAND} -E env bash ${CMAKE_SOURCE_DIR}/tests/report_renders.sh
                   $<TARGET_FILE:oilc> ${CMAKE_SOURCE_DIR}/reports/make_report.py ${CMAKE_BINARY_DIR}/report_test)
  set_tests_properties(report_renders PROPERTIES LABELS report TIMEOUT 1500 COST 1000 FIXTURES_SETUP report_data)
  # The figures by matplotlib's API (tests/report_figures.py): units on every axis, no legend over
  # data, no quoted value off its axis, no clipped data; drawn from report_renders's data (the
  # fixture runs it first, also when this test is run alone), 7 s. Then the same checks
  # against planted defects: each must fail.
  add_test(NAME report_figures COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/report_figures.py
                                       ${CMAKE_SOURCE_DIR}/reports/make_report.py ${CMAKE_BINARY_DIR}/report_test)
  add_test(NAME report_figures_self_test
           COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/report_figures.py --self-test
                   ${CMAKE_SOURCE_DIR}/reports/make_report.py ${CMAKE_BINARY_DIR}/report_test)
  set_tests_properties(report_figures report_figures_self_test PROPERTIES LABELS report TIMEOUT 300
                       FIXTURES_REQUIRED report_data)
endif()
# The include graph: the folders depend one way (model <- analysis <- io <- sweeps <- reports <-
# cli) and no two files include each other (tests/include_graph.py); first its own check that it
# can fail.
add_test(NAME include_graph COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/include_graph.py ${CMAKE_SOURCE_DIR})
add_test(NAME include_graph_self_test COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/include_graph.py --self-test)
set_tests_properties(include_graph include_graph_self_test PROPERTIES LABELS unit)
# The tables of the docs that a command prints are the command's, not copies that drift: the
# claims table and the configuration keys. Checks of the docs, not of memory: not repeated under
# the sanitizers (docs_claims_table: 151 s there, 14 s in Release).
if(NOT OILC_SANITIZE)
  add_test(NAME docs_claims_table
           COMMAND bash ${CMAKE_SOURCE_DIR}/tests/docs_table.sh $<TARGET_FILE:oilc>
                   ${CMAKE_SOURCE_DIR}/docs/thesis-claims.md "| claim | thesis " claims --format markdown)
  add_test(NAME docs_keys_table
           COMMAND bash ${CMAKE_SOURCE_DIR}/tests/docs_table.sh $<TARGET_FILE:oilc>
                   ${CMAKE_SOURCE_DIR}/docs/configuration.md "| key | default | allowed | meaning |" keys --markdown)
  add_test(NAME docs_humanoid_keys_table
           COMMAND bash ${CMAKE_SOURCE_DIR}/tests/docs_table.sh $<TARGET_FILE:oilc>
                   ${CMAKE_SOURCE_DIR}/docs/humanoid.md "| key | default | allowed | meaning |" keys --plant humanoid
                   --markdown)
  add_test(NAME docs_gains_keys_table
           COMMAND bash ${CMAKE_SOURCE_DIR}/tests/docs_table.sh $<TARGET_FILE:oilc>
                   ${CMAKE_SOURCE_DIR}/docs/configuration.md "| gains-file key | default | allowed | meaning |" keys --gains
                   --markdown)
  add_test(NAME docs_key_aliases_table
           COMMAND bash ${CMAKE_SOURCE_DIR}/tests/docs_table.sh $<TARGET_FILE:oilc>
                   ${CMAKE_SOURCE_DIR}/docs/configuration.md "| old name | key |" keys --aliases --markdown)
  set_tests_properties(docs_claims_table docs_keys_table docs_humanoid_keys_table docs_gains_keys_table
                       docs_key_aliases_table PROPERTIES LABELS unit TIMEOUT 600)
endif()
oilc_test(tuning_fit_test tuning_fit_test.cc LIBS oilc_analysis)
oilc_test(mismatch_model_test mismatch_model_test.cc LIBS oilc_analysis)
oilc_test(robustness_test robustness_test.cc LIBS oilc_sweeps)
oilc_test(learning_axes_test learning_axes_test.cc LIBS oilc_analysis)
oilc_test(mismatch_polynomial_test mismatch_polynomial_test.cc LIBS oilc_analysis)
oilc_test(log_fit_test log_fit_test.cc LIBS oilc_reports)
oilc_test(verdict_test verdict_test.cc LIBS oilc_reports)
oilc_test(second_route_test second_route_test.cc LIBS oilc_sweeps)
oilc_test(cli_contract_test cli_contract_test.cc LIBS oilc_analysis)
# GCC 12 reports a false maybe-uninitialized inside <regex> (std::function in the NFA's states)
# when the sanitizers instrument it; only this test uses std::regex.
set_source_files_properties(cli_contract_test.cc PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")
target_compile_definitions(cli_contract_test PRIVATE OILC_BINARY="$<TARGET_FILE:oilc>")
add_dependencies(cli_contract_test oilc)
oilc_test(fuzz_test fuzz_test.cc LIBS oilc_sweeps)
oilc_test(noise_test noise_test.cc LIBS oilc_sweeps)
oilc_test(noise_disturbance_test noise_disturbance_test.cc LIBS oilc_analysis)
oilc_test(q_filter_test q_filter_test.cc allocation_counter.cc LIBS oilc_sweeps)
oilc_test(transient_metrics_test transient_metrics_test.cc LIBS oilc_analysis)
oilc_test(planar_identification_test planar_identification_test.cc LIBS oilc_analysis)
oilc_test(arnoldi_test arnoldi_test.cc LIBS oilc_analysis)
oilc_test(warm_start_test warm_start_test.cc LIBS oilc_analysis)
oilc_test(radius_only_test radius_only_test.cc LIBS oilc_analysis)
oilc_test(frequency_test frequency_test.cc LIBS oilc_sweeps)
oilc_test(prelearn_test prelearn_test.cc LIBS oilc_reports)
add_dependencies(prelearn_test oilc)  # runs the binary beside the tests' folder
target_compile_definitions(prelearn_test PRIVATE OILC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
include(${CMAKE_CURRENT_SOURCE_DIR}/package_tests.cmake)  # install, consumer, Debian package, GNU parallel
oilc_test(pareto_test pareto_test.cc LIBS oilc_reports)
target_compile_definitions(pareto_test PRIVATE OILC_BINARY="$<TARGET_FILE:oilc>" OILC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(pareto_test oilc)
oilc_test(q_filter_report_test q_filter_report_test.cc LIBS oilc_reports)
# Properties that the route comparisons above cannot see (each kills a plausible bug of
# scripts/mutate.sh; docs/testing.md).
oilc_test(merge_shard_set_test merge_shard_set_test.cc LIBS oilc_sweeps)
oilc_test(region_shard_test region_shard_test.cc LIBS oilc_sweeps)
oilc_test(prelearn_validation_test prelearn_validation_test.cc LIBS oilc_sweeps)
oilc_test(noise_properties_test noise_properties_test.cc LIBS oilc_analysis)
oilc_test(fit_spread_test fit_spread_test.cc LIBS oilc_analysis)
oilc_test(planar_boundary_test planar_boundary_test.cc LIBS oilc_sweeps)
