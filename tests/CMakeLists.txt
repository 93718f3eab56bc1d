find_package(GTest REQUIRED)
include(GoogleTest)

# The headers nearly every test program parses (GoogleTest, nlohmann-json,
# Eigen, the standard library's heaviest), compiled once and reused by each:
# they are a fifth to a third of a test program's compile time.
add_library(limbmatch_test_pch OBJECT test_pch.cpp)
function(limbmatch_test_settings name)
  target_compile_options(${name} PRIVATE ${LIMBMATCH_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    LIMBMATCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LIMBMATCH_CLI="$<TARGET_FILE:limbmatch>")
  target_link_libraries(${name} PRIVATE limbmatch::limbmatch GTest::gtest_main)
  # Tests may reach a layer's internal headers (src/LAYER/*.hpp).
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
endfunction()
limbmatch_test_settings(limbmatch_test_pch)
target_precompile_headers(limbmatch_test_pch PRIVATE
  <gtest/gtest.h> <nlohmann/json.hpp> <Eigen/Dense>
  <algorithm> <chrono> <cmath> <filesystem> <fstream> <map> <random> <sstream> <string>
  <thread> <vector>)

# One test program per concept; each links the library. OWN_HEADERS: a
# program whose compile flags differ from the others' (another library's
# definitions) and so cannot take the shared precompiled headers.
function(limbmatch_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "OWN_HEADERS" "" "")
  add_executable(${name} ${name}.cpp ${arg_UNPARSED_ARGUMENTS})
  limbmatch_test_settings(${name})
  if(NOT arg_OWN_HEADERS)
    target_precompile_headers(${name} REUSE_FROM limbmatch_test_pch)
  endif()
  add_dependencies(${name} limbmatch)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

limbmatch_test(limb_test)
limbmatch_test(coefficients_test)
limbmatch_test(dynamics_test)
limbmatch_test(modes_test)
limbmatch_test(cli_coeffs_test)
limbmatch_test(property_test)
include(${CMAKE_CURRENT_LIST_DIR}/simulation.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/search.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/jobs.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/reproduction.cmake)
# limbmatch serve over real HTTP on loopback (an httplib client).
limbmatch_test(serve_test OWN_HEADERS)
target_link_libraries(serve_test PRIVATE PkgConfig::HTTPLIB)
# schema/openapi.json: valid OpenAPI 3.0 (the specification's JSON Schema,
# Debian's openapi-specification), and every answer of a real service as the
# document declares it (tests/openapi_check.py).
add_test(NAME OpenApi.DocumentAndServiceAnswers
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/openapi_check.py
                 --cli $<TARGET_FILE:limbmatch> --source ${PROJECT_SOURCE_DIR})
set_tests_properties(OpenApi.DocumentAndServiceAnswers PROPERTIES TIMEOUT 300)
if(LIMBMATCH_INSTALL)
  include(${CMAKE_CURRENT_LIST_DIR}/package.cmake)
endif()
if(LIMBMATCH_HAVE_PYTHON)
  include(${CMAKE_CURRENT_LIST_DIR}/python.cmake)
endif()

# The layers' include paths: a layer sees the layers below it and no other.
foreach(probe right_way wrong_way)
  add_test(NAME Layering.${probe}
           COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only
                   -I${PROJECT_BINARY_DIR}/src/layers/sim/include
                   -isystem ${EIGEN3_INCLUDE_DIR}
                   ${CMAKE_CURRENT_SOURCE_DIR}/layering/${probe}.cpp)
endforeach()
set_tests_properties(Layering.wrong_way PROPERTIES
  PASS_REGULAR_EXPRESSION "limbmatch/search/search.hpp(: No such file|' file not found)")
