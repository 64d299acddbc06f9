add_library(oilc_reports simulation_output.cc spectrum_output.cc fixed_point_output.cc sweep_output.cc gain_check_output.cc fit_output.cc robustness_report.cc claims.cc verdict.cc report_data.cc noise_output.cc noise_report.cc frequency_output.cc pareto_output.cc pareto_report.cc)
target_sources(oilc_reports PRIVATE prelearn_report.cc)
target_sources(oilc_reports PRIVATE q_filter_report.cc frequency_report.cc)
target_sources(oilc_reports PRIVATE validation_output.cc humanoid_report.cc)  # docs/validation.md, docs/humanoid.md
target_link_libraries(oilc_reports PUBLIC oilc_model oilc_analysis oilc_sweeps nlohmann_json::nlohmann_json)
add_library(oilc::reports ALIAS oilc_reports)  # the name it has when installed (cmake/oilc_install.cmake)
