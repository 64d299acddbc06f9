add_library(oilc_analysis
  lifted_model.cc
  mismatch_model.cc
  plant_mismatch.cc
  mismatch_polynomial.cc
  spectrum.cc
  arnoldi.cc
  characteristic_polynomial.cc
  fixed_point.cc
  identification.cc
  iteration_model.cc
  spectrum_routes.cc
  learning_axes.cc
  model_settings.cc
  robustness.cc
  gain_check.cc
  gain_tuning.cc
  pareto.cc
  log_fit.cc
  noise.cc
  transient_metrics.cc
  frequency.cc
  learning_rate.cc
  split_radius.cc)
target_include_directories(oilc_analysis PUBLIC ${UMFPACK_INCLUDE_DIR})
target_link_libraries(oilc_analysis PUBLIC oilc_model Eigen3::Eigen ${UMFPACK_LIBRARY} PRIVATE ${NLOPT_LIBRARIES} Ceres::ceres TBB::tbb)
# Plain complex products and quotients (no C99 Annex G inf/nan recovery) in the root finder's
# inner loop; every result is checked for finiteness explicitly.
set_source_files_properties(characteristic_polynomial.cc split_radius.cc PROPERTIES COMPILE_OPTIONS "-fcx-limited-range")
add_library(oilc::analysis ALIAS oilc_analysis)  # the name it has when installed (cmake/oilc_install.cmake)
# GCC 12 reports a false use-after-free inside Eigen's aligned_free as inlined into Spectra's
# UpperHessenbergEigen (a known -Wuse-after-free false positive with inlined destructors).
set_source_files_properties(arnoldi.cc PROPERTIES COMPILE_OPTIONS "-Wno-use-after-free")
