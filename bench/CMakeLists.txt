add_library(oilc_bench bench.cc)
target_link_libraries(oilc_bench PUBLIC oilc_sweeps oilc_analysis oilc_humanoid oilc_model nlohmann_json::nlohmann_json TBB::tbb)

add_executable(oilc_micro_bench micro_bench.cc)
target_link_libraries(oilc_micro_bench PRIVATE oilc_analysis oilc_model benchmark::benchmark)
