cmake_minimum_required(VERSION 3.25)
project(oilc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(OILC_WERROR "Treat warnings as errors" OFF)
option(OILC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

add_compile_options(-Wall -Wextra)
# Each binary records only the shared libraries it calls (see Ceres below).
add_link_options(LINKER:--as-needed)
if(OILC_WERROR)
  add_compile_options(-Werror)
endif()
# The sanitised CI build (docs/testing.md, "Under the sanitizers"): AddressSanitizer and the
# arithmetic checks of UndefinedBehaviorSanitizer (signed overflow, shifts, bounds, integer
# division by zero, enums, bools, returns). Not its checks of every pointer (alignment, null, vptr,
# object size, nonnull attributes): inside Eigen's expression templates they made a file take
# about 1.6 times as long to compile at -O1 (analysis/spectrum.cc, docs/testing.md), while
# AddressSanitizer already stops at a null or stray access.
if(OILC_SANITIZE)
  set(OILC_SANITIZERS -fsanitize=address,undefined
                      -fno-sanitize=alignment,null,vptr,object-size,nonnull-attribute,returns-nonnull-attribute)
  add_compile_options(${OILC_SANITIZERS} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(${OILC_SANITIZERS})
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(NLopt REQUIRED)
find_package(Ceres REQUIRED)
# Debian's Ceres names ATLAS's libf77blas and libatlas in its link interface. oilc calls neither
# (Ceres calls LAPACK, and liblapack.so.3 brings its own BLAS), but the linker records libf77blas
# for ATLAS's LAPACK, and the .deb would then depend on libatlas3-base instead of any BLAS and
# LAPACK the machine has chosen (update-alternatives).
# The same names come through BLAS::BLAS, which Ceres's FindSuiteSparse gives SuiteSparse::Config.
foreach(target IN ITEMS Ceres::ceres BLAS::BLAS SuiteSparse::Config)
  if(TARGET ${target})
    get_target_property(links ${target} INTERFACE_LINK_LIBRARIES)
    if(links)
      list(FILTER links EXCLUDE REGEX "/lib(f77blas|atlas)\\.so$")
      set_target_properties(${target} PROPERTIES INTERFACE_LINK_LIBRARIES "${links}")
    endif()
  endif()
endforeach()
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(DART 6.12 REQUIRED COMPONENTS utils-urdf CONFIG)  # the humanoid plant
find_library(UMFPACK_LIBRARY NAMES umfpack REQUIRED)
find_path(UMFPACK_INCLUDE_DIR NAMES umfpack.h PATH_SUFFIXES suitesparse REQUIRED)

configure_file(${CMAKE_SOURCE_DIR}/model/version.h.in ${CMAKE_BINARY_DIR}/generated/oilc_version.h @ONLY)

include_directories(${CMAKE_SOURCE_DIR})

add_subdirectory(model)
add_subdirectory(humanoid)
add_subdirectory(analysis)
add_subdirectory(io)
add_subdirectory(sweeps)
add_subdirectory(reports)
add_subdirectory(bench)

# Everything the front end, the benchmarks and the tests link against.
add_library(oilc_all INTERFACE)
target_link_libraries(oilc_all INTERFACE oilc_model oilc_humanoid oilc_analysis oilc_io oilc_sweeps oilc_reports oilc_bench)

add_subdirectory(cli)
add_subdirectory(python)
include(cmake/oilc_install.cmake)

enable_testing()
add_subdirectory(tests)
