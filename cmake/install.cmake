# Install rules and the CMake package (included from the top level when
# LIMBMATCH_INSTALL is on): another project does
#   find_package(limbmatch 0.1 REQUIRED)   # optionally COMPONENTS ipopt, service
#   target_link_libraries(app PRIVATE limbmatch::limbmatch)   # or limbmatch::service
# (examples/consumer/, examples/service/). limbmatch::limbmatch is the one
# target to link; the per-layer static libraries are exported as
# limbmatch::layer_NAME because it links them, and are an implementation
# detail (their split may change). The service layer and limbmatch::service
# are a set of their own (limbmatchServiceTargets.cmake), loaded for the
# component `service` only: they need cpp-httplib (pkg-config) and SQLite,
# which users of limbmatch::limbmatch need not have.
#
#   PREFIX/bin/limbmatch                          the program
#   PREFIX/bin/limbmatch-serve                    the service (`limbmatch serve` runs it)
#   PREFIX/include/limbmatch/LAYER/*.hpp          the public headers (+ core/version.hpp)
#   PREFIX/lib/liblimbmatch_LAYER.a               the layers (service among them)
#   PREFIX/lib/limbmatch/limbmatch_ipopt.so       the Ipopt backend, loaded on first use
#   PREFIX/lib/cmake/limbmatch/                   limbmatchConfig.cmake and friends
include(CMakePackageConfigHelpers)

set(LIMBMATCH_CONFIG_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/limbmatch)
get_property(limbmatch_layer_targets GLOBAL PROPERTY LIMBMATCH_LAYER_TARGETS)
list(REMOVE_ITEM limbmatch_layer_targets limbmatch_service)

install(TARGETS limbmatch_library ${limbmatch_layer_targets}
  EXPORT limbmatchTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS limbmatch_service_library limbmatch_service
  EXPORT limbmatchServiceTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
if(LIMBMATCH_HAVE_IPOPT)
  # Exported as limbmatch::ipopt_module (an imported MODULE library: nothing
  # links it; $<TARGET_FILE:limbmatch::ipopt_module> names the file).
  install(TARGETS limbmatch_ipopt
    EXPORT limbmatchTargets
    LIBRARY DESTINATION ${LIMBMATCH_IPOPT_MODULE_DIR})
endif()
# limbmatch runs limbmatch-serve from its own directory (`limbmatch serve`).
install(TARGETS limbmatch limbmatch-serve RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/limbmatch
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.hpp")
install(FILES ${LIMBMATCH_GENERATED_INCLUDE}/limbmatch/core/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/limbmatch/core)

install(EXPORT limbmatchTargets
  NAMESPACE limbmatch::
  DESTINATION ${LIMBMATCH_CONFIG_DIR})
install(EXPORT limbmatchServiceTargets
  NAMESPACE limbmatch::
  DESTINATION ${LIMBMATCH_CONFIG_DIR})
configure_package_config_file(cmake/limbmatchConfig.cmake.in
  ${PROJECT_BINARY_DIR}/limbmatchConfig.cmake
  INSTALL_DESTINATION ${LIMBMATCH_CONFIG_DIR})
# Before 1.0 a minor release may change the API: 0.1.x accepts 0.1 requests only.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/limbmatchConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/limbmatchConfig.cmake
              ${PROJECT_BINARY_DIR}/limbmatchConfigVersion.cmake
  DESTINATION ${LIMBMATCH_CONFIG_DIR})
