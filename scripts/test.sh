#!/usr/bin/env bash
# Installs what is missing, builds limbmatch and runs the whole test suite,
# in the Release build and again under sanitizers with the fuzz short runs
# (scripts/sanitize.sh, build-sanitize/).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
scripts/sanitize.sh
