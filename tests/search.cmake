# Tests of the search layer (limbmatch_test(NAME) builds tests/NAME.cpp).
limbmatch_test(design_problem_test)
limbmatch_test(refine_test)
limbmatch_test(enumerate_test)
limbmatch_test(count_test)
limbmatch_test(search_regression_test)
limbmatch_test(search_json_test)
limbmatch_test(search_validate_test)
