# Tests of the simulation layer (limbmatch_test(NAME) builds tests/NAME.cpp).
limbmatch_test(body_dynamics_test)
limbmatch_test(dop853_test)
limbmatch_test(simulate_test)
limbmatch_test(simulate_cli_test)
limbmatch_test(validate_test)
