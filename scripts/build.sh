#!/usr/bin/env bash
# Configures and builds limbmatch (Release by default) into ./build.
set -euo pipefail
cd "$(dirname "$0")/.."
build_type=${LIMBMATCH_BUILD_TYPE:-Release}
cmake -S . -B build -DCMAKE_BUILD_TYPE="$build_type" >/dev/null
cmake --build build -j "$(nproc)"
