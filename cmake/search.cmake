# Sources of the search layer, compiled into limbmatch_core.
target_sources(limbmatch_core PRIVATE
  src/design_space.cpp
)
