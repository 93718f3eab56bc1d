# Sources of the jobs layer (anthropometric presets, design jobs, verification,
# runs, results), compiled into limbmatch_core.
target_sources(limbmatch_core PRIVATE
  src/anthropometry.cpp
  src/output_files.cpp
  src/job.cpp
  src/verify.cpp
  src/run.cpp
  src/results.cpp
)
