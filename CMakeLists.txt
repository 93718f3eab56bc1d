# PROJECT_IS_TOP_LEVEL needs 3.21; Debian 12 ships 3.25.
cmake_minimum_required(VERSION 3.22)
project(limbmatch VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# Built as a part of another project (add_subdirectory, FetchContent),
# limbmatch leaves the build type, the warnings, the tests, the benchmarks and
# the install rules to that project unless asked.
if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
endif()

option(LIMBMATCH_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(LIMBMATCH_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(LIMBMATCH_ENABLE_WARNINGS "Compile limbmatch's code with -Wall -Wextra -Wpedantic"
       ${PROJECT_IS_TOP_LEVEL})
option(LIMBMATCH_INSTALL "Install the library, headers, program and CMake package"
       ${PROJECT_IS_TOP_LEVEL})
option(LIMBMATCH_PYTHON "Build the Python module limbmatch (pybind11; skipped when not found)" ON)
option(LIMBMATCH_WITH_IPOPT
       "Build the Ipopt refinement backend (a module loaded on first use; needs pkg-config ipopt)" ON)

include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(CLI11 REQUIRED)
# zlib (Debian: zlib1g-dev) for the output manifest's CRC-32.
find_package(ZLIB REQUIRED)
# SLEEF (Debian: libsleef-dev) for the vectorised sine-cosine of the swing's
# right-hand side (dynamics/link_trig.hpp). No CMake config: its header and
# library sit in the compiler's default paths, so the layer links it by name
# (and the installed package asks no more of its users than that).
find_path(SLEEF_INCLUDE_DIR sleef.h)
find_library(SLEEF_LIBRARY sleef)
if(NOT SLEEF_INCLUDE_DIR OR NOT SLEEF_LIBRARY)
  message(FATAL_ERROR "limbmatch needs SLEEF's sleef.h and libsleef (Debian: libsleef-dev)")
endif()
set(LIMBMATCH_HAVE_IPOPT OFF)
if(LIMBMATCH_WITH_IPOPT)
  # Ipopt 3.11 ships no CMake config.
  find_package(PkgConfig)
  if(PkgConfig_FOUND)
    pkg_check_modules(IPOPT IMPORTED_TARGET ipopt)
  endif()
  if(IPOPT_FOUND)
    set(LIMBMATCH_HAVE_IPOPT ON)
  else()
    message(WARNING "LIMBMATCH_WITH_IPOPT: pkg-config finds no ipopt (Debian: coinor-libipopt-dev);"
                    " building without the Ipopt backend")
  endif()
endif()
message(STATUS "limbmatch: Ipopt backend ${LIMBMATCH_HAVE_IPOPT}")
# Where the module goes, in the build tree and below the install prefix.
set(LIMBMATCH_IPOPT_MODULE_DIR ${CMAKE_INSTALL_LIBDIR}/limbmatch)

# Sanitizers on every target of the project, e.g. -DLIMBMATCH_SANITIZE=address,undefined
# in a separate build directory; a finding aborts the program, so a test fails.
set(LIMBMATCH_SANITIZE "" CACHE STRING "Sanitizers for every target (address,undefined,...)")
# libFuzzer harnesses (fuzz/, docs/fuzzing.md), clang only; implies address,undefined.
option(LIMBMATCH_FUZZ "Build the libFuzzer harnesses and their short runs as tests (clang)" OFF)
string(REPLACE "," ";" LIMBMATCH_SANITIZE_LIST "${LIMBMATCH_SANITIZE}")
if(LIMBMATCH_FUZZ)
  include(cmake/fuzz.cmake)
endif()
if(LIMBMATCH_SANITIZE_LIST)
  string(REPLACE ";" "," LIMBMATCH_SANITIZERS "${LIMBMATCH_SANITIZE_LIST}")
  add_compile_options(-fsanitize=${LIMBMATCH_SANITIZERS} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${LIMBMATCH_SANITIZERS})
  if("address" IN_LIST LIMBMATCH_SANITIZE_LIST)
    # Every program carries AddressSanitizer's defaults (cmake/asan_options.cpp).
    set(asan_options ${CMAKE_CURRENT_BINARY_DIR}/asan_options.o)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -c ${CMAKE_CURRENT_SOURCE_DIR}/cmake/asan_options.cpp
                            -o ${asan_options} COMMAND_ERROR_IS_FATAL ANY)
    add_link_options("$<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:${asan_options}>")
  endif()
endif()

# Warnings for project code only (dependencies are included as SYSTEM).
set(LIMBMATCH_WARNINGS "")
if(LIMBMATCH_ENABLE_WARNINGS)
  set(LIMBMATCH_WARNINGS -Wall -Wextra -Wpedantic)
endif()

# Unity builds: each target's sources compiled a batch of files at a time, one
# translation unit per batch. The JSON library's, CLI11's and GoogleTest's
# templates are then instantiated and optimised once per batch instead of
# once per file: a cold build takes about half the CPU. OFF compiles file by
# file (a one-file change then recompiles only that file).
option(LIMBMATCH_UNITY_BUILD "Compile each target's sources in unity batches" ${PROJECT_IS_TOP_LEVEL})
if(LIMBMATCH_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()

configure_file(cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/include/limbmatch/core/version.hpp)
include(cmake/layers.cmake)
add_subdirectory(src)
if(LIMBMATCH_INSTALL)
  include(cmake/install.cmake)
endif()
if(LIMBMATCH_PYTHON)
  include(cmake/python.cmake)
endif()

# The count helper of docs/reproduction/ (its test needs it too).
if(PROJECT_IS_TOP_LEVEL OR LIMBMATCH_BUILD_TESTS)
  include(cmake/reproduction.cmake)
endif()
if(LIMBMATCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LIMBMATCH_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(LIMBMATCH_FUZZ)
  add_subdirectory(fuzz)
endif()
