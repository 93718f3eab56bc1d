# Sources of the search layer, compiled into limbmatch_core.
target_sources(limbmatch_core PRIVATE
  src/design_space.cpp
  src/enumerate.cpp
  src/count.cpp
  src/search.cpp
  src/search_json.cpp
  src/design_problem.cpp
  src/refine.cpp
  src/refine_nlopt.cpp
  src/refine_ipopt.cpp
)
