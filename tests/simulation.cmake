# Tests of the simulation layer (tests/STEM.cpp), one program.
limbmatch_test_program(simulation_tests
  body_dynamics_test dop853_test simulate_test cli_simulate_test impact_test event_location_test validate_test)
