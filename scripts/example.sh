#!/usr/bin/env bash
# Installs what is missing, builds limbmatch and runs it on a shipped example.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
echo "== limbmatch coeffs problems/sys_h.json"
build/limbmatch coeffs problems/sys_h.json
echo "== limbmatch modes problems/sys_h.json"
build/limbmatch modes problems/sys_h.json
