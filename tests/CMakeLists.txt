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

# One test program per layer, each file of it the tests of one concept
# (search_test.cpp for search). A program compiles its files in a few unity
# batches (LIMBMATCH_UNITY_BUILD), so GoogleTest's and the JSON library's
# templates are instantiated once per batch rather than once per file, and
# links once. OWN_HEADERS: a program whose compile flags differ from the
# others' (another library's definitions) and so cannot take the shared
# precompiled headers.
#
#   limbmatch_test_program(PROGRAM [OWN_HEADERS] STEM ...)   # tests/STEM.cpp
function(limbmatch_test_program program)
  cmake_parse_arguments(PARSE_ARGV 1 arg "OWN_HEADERS" "" "")
  list(TRANSFORM arg_UNPARSED_ARGUMENTS APPEND .cpp)
  add_executable(${program} ${arg_UNPARSED_ARGUMENTS})
  limbmatch_test_settings(${program})
  if(NOT arg_OWN_HEADERS)
    target_precompile_headers(${program} REUSE_FROM limbmatch_test_pch)
  endif()
  add_dependencies(${program} limbmatch)
  gtest_discover_tests(${program} DISCOVERY_TIMEOUT 60)
endfunction()

# The model and the dynamics.
limbmatch_test_program(model_tests
  limb_test coefficients_test dynamics_test modes_test cli_coeffs_test property_test)
include(${CMAKE_CURRENT_LIST_DIR}/simulation.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/search.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/jobs.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/reproduction.cmake)
# limbmatch serve over real HTTP on loopback (an httplib client).
limbmatch_test_program(serve_test OWN_HEADERS serve_test)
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
