# Tests of the search layer (limbmatch_test(NAME) builds tests/NAME.cpp).
