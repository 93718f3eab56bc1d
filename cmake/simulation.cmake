# Sources of the simulation layer, compiled into limbmatch_core.
target_sources(limbmatch_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/../src/body_dynamics.cpp
  ${CMAKE_CURRENT_LIST_DIR}/../src/scenario.cpp
  ${CMAKE_CURRENT_LIST_DIR}/../src/simulate.cpp
  ${CMAKE_CURRENT_LIST_DIR}/../src/scenario_json.cpp
)
