# Installation of oilc as a library (docs/library.md): the five module libraries as the exported
# targets oilc::model, oilc::analysis, oilc::io, oilc::sweeps and oilc::reports, the public
# header <oilc/oilc.h> (the stable entry points) and beside it, under
# <prefix>/include/oilc/internal/<module>/, the modules' own headers (usable, not stable: they
# may change between minor versions; the public header includes what it needs of them), a CMake package
# (find_package(oilc CONFIG)), the `oilc` program, the Python module, and a Debian package by
# CPack. The libraries stay static and are compiled as position-independent code, so that they
# link into the Python extension and into a consumer's shared objects alike.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(OILC_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/oilc" CACHE STRING "where oilcConfig.cmake is installed")

# One export set per module, so that the package config loads (and finds the dependencies of)
# only the modules a consumer asks for with COMPONENTS.
set(OILC_EXPORTED_MODULES model analysis io sweeps reports)
foreach(module IN LISTS OILC_EXPORTED_MODULES)
  set_target_properties(oilc_${module} PROPERTIES EXPORT_NAME ${module} POSITION_INDEPENDENT_CODE ON)
  # <oilc/oilc.h> from include/, the internal headers' own "model/learner.h" from internal/.
  target_include_directories(oilc_${module} INTERFACE
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/oilc/internal> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  install(TARGETS oilc_${module} EXPORT oilc-${module}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
  install(EXPORT oilc-${module} NAMESPACE oilc:: FILE oilc-${module}-targets.cmake
          DESTINATION ${OILC_INSTALL_CMAKEDIR} COMPONENT dev)
  # The module's headers by name, not its folder: a folder copy would also carry whatever a
  # checkout holds beside them (reports/out/ of a report run, __pycache__/) as empty folders.
  file(GLOB headers CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${module}/*.h)
  list(FILTER headers EXCLUDE REGEX "/yaml_document\\.h$")  # internal: yaml-cpp is private to oilc::model
  install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/oilc/internal/${module} COMPONENT dev)
endforeach()
install(FILES ${CMAKE_BINARY_DIR}/generated/oilc_version.h ${CMAKE_SOURCE_DIR}/include/oilc/oilc.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/oilc COMPONENT dev)

configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/oilcConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/cmake/oilcConfig.cmake
                              INSTALL_DESTINATION ${OILC_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cmake/oilcConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cmake/oilcConfig.cmake ${CMAKE_BINARY_DIR}/cmake/oilcConfigVersion.cmake
        DESTINATION ${OILC_INSTALL_CMAKEDIR} COMPONENT dev)

install(TARGETS oilc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)

# A Debian package of the whole toolkit: `cpack -G DEB` in the build directory. The version is
# project(VERSION) of the top-level CMakeLists.txt, the one place it is set.
set(CPACK_PACKAGE_NAME oilc)
set(CPACK_PACKAGE_VENDOR "oilc")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Analysis and verification of VRP-OILC learning control for biped walking")
set(CPACK_PACKAGE_CONTACT "oilc maintainers <oilc@localhost>")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # the program's and the Python extension's run-time libraries
# The CMake package and the headers need the development packages of what the libraries link.
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libeigen3-dev, libsuitesparse-dev, libnlopt-cxx-dev, libceres-dev, libtbb-dev, nlohmann-json3-dev, libyaml-cpp-dev, python3-numpy")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
include(CPack)
