# libFuzzer harnesses (docs/fuzzing.md), built with LIMBMATCH_FUZZ=ON and
# clang. Each harness NAME is fuzz/NAME.cpp with its seeds in fuzz/corpus/NAME/;
# the test Fuzz.NAME runs it from those seeds for a few seconds (new inputs go
# to the build tree, never to the checked-in corpus); scripts/fuzz.sh NAME
# SECONDS runs it for longer.
set(LIMBMATCH_FUZZ_RUNS 20000 CACHE STRING "Executions of each harness in its Fuzz.NAME test")
set(LIMBMATCH_FUZZ_SECONDS 10 CACHE STRING "Time limit [s] of each harness in its Fuzz.NAME test")

# Coverage for libFuzzer in the library's layers only (the tests and the
# program need none). The numerical layers keep their edge coverage without
# the tracing of integer comparisons (Eigen's index loops): it made a
# simulation several times slower and guides no floating-point branch.
get_property(layer_targets GLOBAL PROPERTY LIMBMATCH_LAYER_TARGETS)
foreach(target IN LISTS layer_targets)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()
foreach(layer dynamics sim search verify)
  target_compile_options(limbmatch_${layer} PRIVATE -fno-sanitize-coverage=trace-cmp)
endforeach()

function(limbmatch_fuzzer name)
  add_executable(fuzz_${name} ${name}.cpp)
  target_compile_options(fuzz_${name} PRIVATE ${LIMBMATCH_WARNINGS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE limbmatch::limbmatch)
  if(LIMBMATCH_BUILD_TESTS)
    add_test(NAME Fuzz.${name}
      COMMAND ${CMAKE_COMMAND}
        -DFUZZER=$<TARGET_FILE:fuzz_${name}>
        -DSEEDS=${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
        -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/runs/${name}
        -DRUNS=${LIMBMATCH_FUZZ_RUNS}
        -DSECONDS=${LIMBMATCH_FUZZ_SECONDS}
        -P ${CMAKE_CURRENT_SOURCE_DIR}/short_run.cmake)
    set_tests_properties(Fuzz.${name} PROPERTIES LABELS fuzz
                         TIMEOUT ${LIMBMATCH_FUZZ_TIMEOUT})
  endif()
endfunction()
math(EXPR LIMBMATCH_FUZZ_TIMEOUT "${LIMBMATCH_FUZZ_SECONDS} * 3 + 60")

limbmatch_fuzzer(limb_json)
limbmatch_fuzzer(scenario_json)
limbmatch_fuzzer(job_json)
limbmatch_fuzzer(simulate)
