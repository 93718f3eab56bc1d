# Tests of the jobs layer (limbmatch_test(NAME) builds tests/NAME.cpp).
limbmatch_test(anthropometry_test)
limbmatch_test(job_test)
limbmatch_test(verify_test)
limbmatch_test(cli_run_test)
# The streaming JSON writer.
limbmatch_test(json_writer_test)
# The cancellation token through every layer, with its latency figures.
limbmatch_test(cancellation_test)
# The one pipeline (run_job) and its documents.
limbmatch_test(run_test)
# Long jobs: the capped Pareto set, progress, the time estimate, --help.
limbmatch_test(long_jobs_test)
# Reading JSON under the input limits.
limbmatch_test(json_input_test)
# A run's files published as one set (staging, manifest, cancellation, faults).
limbmatch_test(output_files_test)
# report.html: true to results.json, rebuilt by `limbmatch report`, drawn by
# headless Chromium (tests/check_report.py, tests/browser_report.py).
limbmatch_test(report_test)
