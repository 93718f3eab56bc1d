# Benchmarks of the jobs layer (limbmatch_benchmark(NAME) builds benchmarks/NAME.cpp).
