#!/usr/bin/env bash
# Installs what is missing, builds limbmatch and runs the main job on a
# shipped example: paper 2's Sys H kinematic search, refined and verified.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
build/limbmatch run problems/sys_h_kinematic.json --out results/sys_h_kinematic
echo "== results/sys_h_kinematic/results.json: best design per objective"
/usr/bin/python3 - <<'PY'
import json
r = json.load(open("results/sys_h_kinematic/results.json"))
print(f"{r['search']['solutions']} solutions in {r['search']['points']} grid points")
for d in r["designs"]:
    if d["label"].startswith("best:") or (d["origin"] == "refine" and d["label"].endswith(":0")):
        v = d.get("verification", {})
        print(f"{d['label']:34s} total mass {d['total_mass']:8.4f} kg  ratio {d['mass_ratio']:7.4f}"
              f"  verified {v.get('verified')}")
PY
