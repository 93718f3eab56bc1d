#!/usr/bin/env bash
# Installs every Debian package limbmatch needs to build, test and benchmark,
# and the report's Vega-Lite scripts (report/package-lock.json) with npm.
# Idempotent and fast when everything is present: apt is only touched when a
# package is missing, npm only when report/node_modules is missing or older
# than the lock file.
set -euo pipefail

packages=(
  g++ cmake make pkg-config
  clang libclang-rt-14-dev
  libeigen3-dev libnlopt-cxx-dev coinor-libipopt-dev libtbb-dev libsleef-dev
  nlohmann-json3-dev zlib1g-dev libboost-dev libcli11-dev libcpp-httplib-dev libsqlite3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-numpy python3-scipy python3-matplotlib python3-jsonschema
  openapi-specification  # the OpenAPI 3.0 JSON Schema, to check schema/openapi.json
  pybind11-dev python3-dev python3-pytest python3-pandas
)
# Headless Chromium loads the reports in the tests (tests/browser_report.py);
# npm for the report's scripts; a machine whose node already brings npm (a
# nodejs package from elsewhere) keeps it: Debian's npm would not install
# beside it.
packages+=(chromium)
if ! command -v npm >/dev/null; then packages+=(npm); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The scripts report.html inlines (the build embeds them): pinned versions.
report_dir="$(cd "$(dirname "$0")/.." && pwd)/report"
if [ ! -f "$report_dir/node_modules/.package-lock.json" ] ||
   [ "$report_dir/package-lock.json" -nt "$report_dir/node_modules/.package-lock.json" ]; then
  echo "setup: npm ci in $report_dir" >&2
  (cd "$report_dir" && npm ci --no-audit --no-fund --loglevel=error)
fi
