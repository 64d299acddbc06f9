# A robot-side program built against an installed oilc (docs/library.md):
#   cmake -S examples/consumer -B consumer-build -DCMAKE_PREFIX_PATH=<oilc prefix>
#   cmake --build consumer-build && ctest --test-dir consumer-build
cmake_minimum_required(VERSION 3.25)
project(oilc_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(oilc CONFIG REQUIRED)

add_executable(my_controller my_controller.cc)
target_compile_options(my_controller PRIVATE -Wall -Wextra -Werror)
target_link_libraries(my_controller PRIVATE oilc::model oilc::analysis)

enable_testing()
# The controller's own CI: its gains pass the check and its learner loop allocates nothing.
add_test(NAME controller_gains_and_loop COMMAND my_controller --kf 0.9 --kl 0.8 --margin 0.05)
# The check is not a formality: gains beyond the true boundary (k_l = 2.1 > 1.99858 at
# T_iter = 2.4 s, k_f = 1) make the program fail with exit status 1.
add_test(NAME controller_rejects_unstable_gains COMMAND my_controller --kf 1 --kl 2.1)
set_tests_properties(controller_rejects_unstable_gains PROPERTIES WILL_FAIL TRUE)
add_test(NAME controller_rejects_unstable_gains_verdict COMMAND my_controller --kf 1 --kl 2.1)
set_tests_properties(controller_rejects_unstable_gains_verdict PROPERTIES PASS_REGULAR_EXPRESSION "gain check FAILED")
