# Benchmarks of the search layer (limbmatch_benchmark(NAME) builds benchmarks/NAME.cpp).
limbmatch_benchmark(refine_bench)
limbmatch_benchmark(enumerate_bench)
target_compile_definitions(enumerate_bench PRIVATE LIMBMATCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
