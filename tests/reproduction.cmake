# docs/reproduction.md regenerated (fast subset) and compared number by number.
# One ctest test for the whole program: its tests share one generator run,
# which per-test discovery would repeat for each.
add_executable(reproduction_test reproduction_test.cpp)
target_compile_options(reproduction_test PRIVATE ${LIMBMATCH_WARNINGS})
target_compile_definitions(reproduction_test PRIVATE
  LIMBMATCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LIMBMATCH_CLI="$<TARGET_FILE:limbmatch>"
  LIMBMATCH_REPRODUCE_COUNT="$<TARGET_FILE:limbmatch_reproduce_count>")
target_link_libraries(reproduction_test PRIVATE limbmatch::limbmatch GTest::gtest_main)
target_include_directories(reproduction_test PRIVATE ${PROJECT_SOURCE_DIR}/src)
add_dependencies(reproduction_test limbmatch limbmatch_reproduce_count)
add_test(NAME Reproduction COMMAND reproduction_test)
