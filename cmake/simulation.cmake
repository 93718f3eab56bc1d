# Sources of the simulation layer, compiled into limbmatch_core.
target_sources(limbmatch_core PRIVATE
)
