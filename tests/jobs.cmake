# Tests of the jobs layer (tests/STEM.cpp), one program: anthropometric
# presets, jobs and verification, `limbmatch run`, the streaming JSON writer,
# the cancellation token through every layer (with its latency figures), the
# one pipeline (run_job) and its documents, long jobs (the capped Pareto set,
# progress, the time estimate, --help), reading JSON under the input limits,
# a run's files published as one set (staging, manifest, cancellation,
# faults), and report.html: true to results.json, rebuilt by `limbmatch
# report`, drawn by headless Chromium (tests/check_report.py,
# tests/browser_report.py).
limbmatch_test_program(job_tests
  anthropometry_test job_test verify_test cli_run_test json_writer_test cancellation_test
  run_test long_jobs_test json_input_test output_files_test report_test)
