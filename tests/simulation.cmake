# Tests of the simulation layer (limbmatch_test(NAME) builds tests/NAME.cpp).
limbmatch_test(body_dynamics_test)
limbmatch_test(dop853_test)
limbmatch_test(simulate_test)
limbmatch_test(cli_simulate_test)
limbmatch_test(impact_test)
limbmatch_test(event_location_test)
limbmatch_test(validate_test)
