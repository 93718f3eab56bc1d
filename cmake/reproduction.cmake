# docs/reproduction/: the exact-count helper the reproduction generator
# (docs/reproduction/reproduce.py) calls for grids too fine to enumerate.
add_executable(limbmatch_reproduce_count docs/reproduction/count.cpp)
target_compile_options(limbmatch_reproduce_count PRIVATE ${LIMBMATCH_WARNINGS})
target_link_libraries(limbmatch_reproduce_count PRIVATE limbmatch::limbmatch)
