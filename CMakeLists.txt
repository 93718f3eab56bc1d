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
option(LIMBMATCH_WITH_IPOPT
       "Build the Ipopt refinement backend (a module loaded on first use; needs pkg-config ipopt)" ON)

include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(CLI11 REQUIRED)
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
