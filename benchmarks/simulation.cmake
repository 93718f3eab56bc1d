# Benchmarks of the simulation layer (limbmatch_benchmark(NAME) builds benchmarks/NAME.cpp).
limbmatch_benchmark(simulate_bench)
