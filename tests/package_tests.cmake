# Tests of oilc as a package (docs/library.md, docs/cluster.md), included from tests/CMakeLists.txt.
# The pytest suite of the Python module (python/tests/, docs/python.md) and the example notebook, when the
# module is built (not under OILC_SANITIZE: python/CMakeLists.txt).
if(TARGET oilc_python)
  add_test(NAME python_pytest
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${OILC_PYTHON_DIR} OILC_BINARY=$<TARGET_FILE:oilc>
                   OILC_SOURCE_DIR=${CMAKE_SOURCE_DIR} PYTHONDONTWRITEBYTECODE=1 MPLBACKEND=Agg
                   MPLCONFIGDIR=${CMAKE_BINARY_DIR}/python_test_matplotlib
                   ${OILC_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider --basetemp=${CMAKE_BINARY_DIR}/python_test_tmp
                   ${CMAKE_SOURCE_DIR}/python/tests)
  set_tests_properties(python_pytest PROPERTIES LABELS python TIMEOUT 900)
  # The example notebook of the whole gain selection, executed by Debian's jupyter-nbconvert and
  # python3-ipykernel (scripts/install-deps.sh) so that it cannot rot; it writes only into a
  # temporary directory (tests/notebook_runs.sh checks that, and that it is committed cleared).
  add_test(NAME python_notebook
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${OILC_PYTHON_DIR} bash ${CMAKE_SOURCE_DIR}/tests/notebook_runs.sh
                   ${CMAKE_SOURCE_DIR}/examples/gain_selection.ipynb)
  set_tests_properties(python_notebook PROPERTIES LABELS python TIMEOUT 300)
endif()
# A sweep sharded with GNU parallel and merged equals the unsharded run byte for byte.
add_test(NAME sharded_sweep_gnu_parallel
         COMMAND bash ${CMAKE_SOURCE_DIR}/tests/sharded_parallel.sh $<TARGET_FILE:oilc> ${CMAKE_BINARY_DIR}/sharded_parallel_test)
set_tests_properties(sharded_sweep_gnu_parallel PROPERTIES LABELS package TIMEOUT 300)
# Not under OILC_SANITIZE: the installed static libraries are instrumented, and a consumer
# (or a Debian package) of them would need the sanitiser runtime; the Release suite runs both.
if(NOT OILC_SANITIZE)
  # Install into a directory of the build tree, build examples/consumer against it, run its tests.
  add_test(NAME consumer_against_install
           COMMAND bash ${CMAKE_SOURCE_DIR}/tests/consumer_install.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
                   ${CMAKE_BINARY_DIR}/consumer_test)
  set_tests_properties(consumer_against_install PROPERTIES LABELS package TIMEOUT 900)
  # `cpack -G DEB` from the build: the package's version and the files a robot team needs.
  add_test(NAME debian_package
           COMMAND bash ${CMAKE_SOURCE_DIR}/tests/debian_package.sh ${CMAKE_BINARY_DIR} ${PROJECT_VERSION}
                   ${CMAKE_BINARY_DIR}/debian_package_test)
  set_tests_properties(debian_package PROPERTIES LABELS package TIMEOUT 900)
endif()
