# Tests of the search layer (limbmatch_test(NAME) builds tests/NAME.cpp).
limbmatch_test(design_problem_test)
limbmatch_test(refine_test)
limbmatch_test(enumerate_test)
limbmatch_test(count_test)
limbmatch_test(search_test)
limbmatch_test(search_json_test)

# Both suites again as if the Ipopt module were missing (LIMBMATCH_IPOPT_MODULE
# names a file that does not exist): the comparisons with Ipopt skip, an Ipopt
# solve fails saying why, the default solvers leave Ipopt out with a note and
# a job naming it is refused.
foreach(suite refine search_json)
  add_test(NAME ${suite}_test.WithoutIpoptModule COMMAND ${suite}_test)
  set_tests_properties(${suite}_test.WithoutIpoptModule PROPERTIES
    ENVIRONMENT "LIMBMATCH_IPOPT_MODULE=${CMAKE_CURRENT_BINARY_DIR}/no_such_ipopt_module.so"
    TIMEOUT 300)
endforeach()
limbmatch_test(link_algebra_test)
limbmatch_test(search_validate_test)
# Why a search finds no design.
limbmatch_test(feasibility_test)
# The nearest level: under a mass budget, the design swinging closest.
limbmatch_test(nearest_test)
