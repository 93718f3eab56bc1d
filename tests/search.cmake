# Tests of the search layer (tests/STEM.cpp), one program: the design problem
# and refinement, enumeration and counting, the search and its JSON, the link
# algebra, validation, why a search finds no design (feasibility) and the
# nearest level (under a mass budget, the design swinging closest).
limbmatch_test_program(search_tests
  design_problem_test refine_test enumerate_test count_test search_test search_json_test
  link_algebra_test search_validate_test feasibility_test nearest_test)

# The refinement and search-job suites again as if the Ipopt module were
# missing (LIMBMATCH_IPOPT_MODULE names a file that does not exist): the
# comparisons with Ipopt skip, an Ipopt solve fails saying why, the default
# solvers leave Ipopt out with a note and a job naming it is refused.
foreach(suite refine search_json)
  if(suite STREQUAL refine)
    set(filter "Refine*:SimilarRefine.*:*SysHRefine*")
  else()
    set(filter "SearchCli.*:SearchJson.*")
  endif()
  add_test(NAME ${suite}_test.WithoutIpoptModule COMMAND search_tests --gtest_filter=${filter})
  set_tests_properties(${suite}_test.WithoutIpoptModule PROPERTIES
    ENVIRONMENT "LIMBMATCH_IPOPT_MODULE=${CMAKE_CURRENT_BINARY_DIR}/no_such_ipopt_module.so"
    TIMEOUT 300)
endforeach()
