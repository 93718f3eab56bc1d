# Tests of the jobs layer (limbmatch_test(NAME) builds tests/NAME.cpp).
