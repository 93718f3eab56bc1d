# Tests of the simulation layer (limbmatch_test(NAME) builds tests/NAME.cpp).
