# Benchmarks of the search layer (limbmatch_benchmark(NAME) builds benchmarks/NAME.cpp).
limbmatch_benchmark(refine_bench)
limbmatch_benchmark(enumerate_bench)
limbmatch_benchmark(nearest_bench)
