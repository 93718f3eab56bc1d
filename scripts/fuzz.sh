#!/usr/bin/env bash
# A long fuzz run: scripts/fuzz.sh NAME SECONDS [libFuzzer flags...], NAME one
# of limb_json, scenario_json, job_json, simulate (docs/fuzzing.md). Builds
# the sanitized tree (scripts/sanitize.sh --build-only) and runs
# build-sanitize/fuzz/fuzz_NAME from the seeds in fuzz/corpus/NAME for
# SECONDS seconds. What it learns stays in build-sanitize/fuzz/long/NAME
# (kept from run to run); a crash is written there as crash-* and the run
# stops: reproduce it with build-sanitize/fuzz/fuzz_NAME FILE.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -lt 2 ]; then
  echo "usage: scripts/fuzz.sh NAME SECONDS [libFuzzer flags...]" >&2
  echo "NAME: $(ls fuzz/corpus | tr '\n' ' ')" >&2
  exit 2
fi
name=$1 seconds=$2
shift 2
if [ ! -d "fuzz/corpus/$name" ]; then echo "fuzz.sh: no harness $name" >&2; exit 2; fi
scripts/sanitize.sh --build-only >/dev/null
work=build-sanitize/fuzz/long/$name
mkdir -p "$work/corpus"
exec "build-sanitize/fuzz/fuzz_$name" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix="$work/" "$@" "$work/corpus" "fuzz/corpus/$name"
