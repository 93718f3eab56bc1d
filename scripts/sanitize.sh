#!/usr/bin/env bash
# Configures and builds limbmatch with clang and the address, undefined and
# float-cast-overflow sanitizers (any finding aborts) plus the libFuzzer
# harnesses into ./build-sanitize, then runs the whole test suite there,
# the fuzz short runs included (docs/fuzzing.md). -O1 without debug info
# beyond line tables, no benchmarks, no install rules or package test, no
# Python module (an extension under ASan needs the runtime preloaded):
# this build is for finding bugs, not for shipping. `--build-only` stops
# after the build.
set -euo pipefail
cd "$(dirname "$0")/.."
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S . -B build-sanitize -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug \
  "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -gline-tables-only" "${launcher[@]}" \
  -DLIMBMATCH_SANITIZE=address,undefined,float-cast-overflow -DLIMBMATCH_FUZZ=ON \
  -DLIMBMATCH_BUILD_BENCHMARKS=OFF -DLIMBMATCH_INSTALL=OFF -DLIMBMATCH_PYTHON=OFF >/dev/null
cmake --build build-sanitize -j "$(nproc)"
if [ "${1:-}" = --build-only ]; then exit 0; fi
ctest --test-dir build-sanitize --output-on-failure -j "$(nproc)"
