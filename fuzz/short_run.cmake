# One short fuzz run (the Fuzz.NAME tests): FUZZER from the seeds in SEEDS,
# at most RUNS executions or SECONDS seconds, a fixed seed; new inputs and
# any crash file go to WORK_DIR (emptied first), never to the checked-in seeds.
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR}/corpus)
execute_process(
  COMMAND ${FUZZER} -seed=1 -runs=${RUNS} -max_total_time=${SECONDS} -timeout=10
          -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=${WORK_DIR}/
          ${WORK_DIR}/corpus ${SEEDS}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  file(GLOB artifacts ${WORK_DIR}/crash-* ${WORK_DIR}/timeout-* ${WORK_DIR}/leak-*
                      ${WORK_DIR}/oom-* ${WORK_DIR}/slow-unit-*)
  message(FATAL_ERROR "${FUZZER} failed (${rc}); reproduce with: ${FUZZER} ${artifacts}")
endif()
