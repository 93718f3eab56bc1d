cmake_minimum_required(VERSION 3.22)
project(limbmatch VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LIMBMATCH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LIMBMATCH_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
# Ipopt 3.11 ships no CMake config; its headers need HAVE_CSTDDEF.
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

# Sanitizers on every target of the project, e.g. -DLIMBMATCH_SANITIZE=address,undefined
# in a separate build directory; a finding aborts the program, so a test fails.
set(LIMBMATCH_SANITIZE "" CACHE STRING "Sanitizers for every target (address,undefined,...)")
if(LIMBMATCH_SANITIZE)
  add_compile_options(-fsanitize=${LIMBMATCH_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${LIMBMATCH_SANITIZE})
endif()

# Warnings for project code only (dependencies are included as SYSTEM).
set(LIMBMATCH_WARNINGS -Wall -Wextra -Wpedantic)

configure_file(cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/include/limbmatch/core/version.hpp)
include(cmake/layers.cmake)
add_subdirectory(src)
include(cmake/reproduction.cmake)

if(LIMBMATCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LIMBMATCH_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
