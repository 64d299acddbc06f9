# The Python module `oilc` (docs/python.md): python/oilc/ (pure Python: the result objects and
# the sweep's CSV reader) plus the compiled oilc/_oilc extension (pybind11), both assembled in
# ${CMAKE_BINARY_DIR}/python/oilc so that PYTHONPATH=build/python python3 -c "import oilc" works
# after scripts/build.sh. Built for Debian's /usr/bin/python3, which has numpy and pytest.
#
# Not built under OILC_SANITIZE: an extension compiled with AddressSanitizer cannot be loaded
# into an uninstrumented interpreter (without LD_PRELOAD of the runtime), so the sanitised CI
# build leaves out the module and its tests; the Release suite runs them.
option(OILC_PYTHON "Build the Python module and its pytest suite" ON)
if(OILC_SANITIZE OR NOT OILC_PYTHON)
  message(STATUS "oilc: Python module not built (OILC_SANITIZE=${OILC_SANITIZE}, OILC_PYTHON=${OILC_PYTHON})")
  return()
endif()

if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)  # Debian's python3-numpy, -pytest, -pybind11 belong to it
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(OILC_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
pybind11_add_module(oilc_python MODULE NO_EXTRAS oilc_module.cc)
set_target_properties(oilc_python PROPERTIES OUTPUT_NAME _oilc LIBRARY_OUTPUT_DIRECTORY ${OILC_PYTHON_DIR}/oilc
                                             CXX_VISIBILITY_PRESET hidden)
target_link_libraries(oilc_python PRIVATE oilc::reports oilc::sweeps oilc::io oilc::analysis oilc::model)
configure_file(oilc/__init__.py ${OILC_PYTHON_DIR}/oilc/__init__.py COPYONLY)

set(OILC_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING "where `cmake --install` puts the Python package")
install(TARGETS oilc_python LIBRARY DESTINATION ${OILC_PYTHON_INSTALL_DIR}/oilc COMPONENT python)
install(FILES oilc/__init__.py DESTINATION ${OILC_PYTHON_INSTALL_DIR}/oilc COMPONENT python)

# The pytest suite (every function against the `oilc` command's JSON) is registered in
# tests/package_tests.cmake, after enable_testing().
set(OILC_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "the interpreter of the Python module")
set(OILC_PYTHON_DIR ${OILC_PYTHON_DIR} CACHE INTERNAL "where the Python package is assembled")
