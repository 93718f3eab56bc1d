# Sources of the jobs layer (anthropometric presets, design jobs, verification,
# results), compiled into limbmatch_core.
target_sources(limbmatch_core PRIVATE
  src/anthropometry.cpp
  src/output_files.cpp
)
