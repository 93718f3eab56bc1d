find_package(GTest REQUIRED)
include(GoogleTest)

# One test program per concept; each links the core library.
function(limbmatch_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_compile_options(${name} PRIVATE ${LIMBMATCH_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    LIMBMATCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LIMBMATCH_CLI="$<TARGET_FILE:limbmatch>")
  target_link_libraries(${name} PRIVATE limbmatch_core GTest::gtest_main)
  add_dependencies(${name} limbmatch)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

limbmatch_test(limb_test)
limbmatch_test(coefficients_test)
limbmatch_test(dynamics_test)
limbmatch_test(modes_test)
limbmatch_test(cli_test)
include(${CMAKE_CURRENT_LIST_DIR}/simulation.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/search.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/jobs.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/reproduction.cmake)
