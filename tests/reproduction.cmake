# docs/reproduction.md regenerated (fast subset) and compared number by number.
limbmatch_test(reproduction_test)
add_dependencies(reproduction_test limbmatch_reproduce_count)
target_compile_definitions(reproduction_test PRIVATE
  LIMBMATCH_REPRODUCE_COUNT="$<TARGET_FILE:limbmatch_reproduce_count>")
