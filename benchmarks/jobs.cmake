# Benchmarks of the jobs layer (limbmatch_benchmark(NAME) builds benchmarks/NAME.cpp).
# The cases benchmarks/run measures beside its Python comparators.
limbmatch_benchmark(swing_scaling_bench)
limbmatch_benchmark(search_scaling_bench)
