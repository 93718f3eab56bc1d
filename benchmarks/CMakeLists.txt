find_package(benchmark REQUIRED)

function(limbmatch_benchmark name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_compile_options(${name} PRIVATE ${LIMBMATCH_WARNINGS})
  target_link_libraries(${name} PRIVATE limbmatch::limbmatch benchmark::benchmark_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(${name} PRIVATE LIMBMATCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

limbmatch_benchmark(dynamics_bench)
include(${CMAKE_CURRENT_LIST_DIR}/simulation.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/search.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/jobs.cmake)

# The load client of benchmarks/harness/serve_bench.py (limbmatch serve).
find_package(Threads REQUIRED)
add_executable(serve_load serve_load.cpp)
target_compile_options(serve_load PRIVATE ${LIMBMATCH_WARNINGS})
target_link_libraries(serve_load PRIVATE PkgConfig::HTTPLIB Threads::Threads)
