#!/usr/bin/env python3
"""How far `limbmatch validate`'s estimated_search_seconds is from the
measured search time, for both methods, on the shipped jobs and finer grids.

    benchmarks/estimate/estimate_vs_measured.py BUILD/limbmatch [--threads N] [--quick]

For each job it prints the grid points, the estimate, the search's own
seconds (`seconds` of `limbmatch search`, refinement off) and their ratio
estimate / measured; the model (search_work_model, src/search/search.cpp)
is meant to keep every ratio within [1/3, 3]. --quick leaves out the jobs
that take more than a few seconds. Timings, so not a test: run it on a quiet
machine after changing the search, and recalibrate when a ratio drifts out.
"""
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def variants():
    """(name, job document, slow) for every case."""
    out = []
    problems = os.path.join(ROOT, "problems")
    for name in sorted(os.listdir(problems)):
        with open(os.path.join(problems, name)) as f:
            job = json.load(f)
        if "design" in job:
            out.append((name, job, False))
    with open(os.path.join(problems, "sys_h_kinematic.json")) as f:
        elim = json.load(f)
    with open(os.path.join(problems, "sys_h_kinematic_grid.json")) as f:
        grid = json.load(f)
    for step, slow in [(0.02, False), (0.01, False), (0.005, False), (0.003, True), (0.002, True)]:
        j = json.loads(json.dumps(elim))
        j["search"]["position_step"] = step
        out.append((f"sys_h_kinematic eliminate {step * 1000:g} mm", j, slow))
    for step, tol, slow in [(0.02, 0.01, False), (0.01, 0.01, True), (0.005, 0.01, True),
                            (0.02, 0.001, False), (0.01, 0.001, False), (0.005, 0.001, True)]:
        j = json.loads(json.dumps(grid))
        j["search"]["position_step"] = step
        j["search"]["tolerance"] = tol
        out.append((f"sys_h_kinematic grid {step * 1000:g} mm tol {tol:g}", j, slow))
    return out


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    cli = sys.argv[1]
    threads = 2
    if "--threads" in sys.argv:
        threads = int(sys.argv[sys.argv.index("--threads") + 1])
    quick = "--quick" in sys.argv
    print(f"{'job':<48} {'method':<9} {'points':>10} {'estimate s':>11} {'measured s':>11} {'ratio':>7}")
    worst = 1.0
    with tempfile.TemporaryDirectory() as tmp:
        for name, job, slow in variants():
            if slow and quick:
                continue
            job.setdefault("search", {})["threads"] = threads
            job["search"]["max_points"] = 1e30
            job["refine"] = {"enabled": False}
            path = os.path.join(tmp, "job.json")
            with open(path, "w") as f:
                json.dump(job, f)
            v = json.loads(subprocess.run([cli, "validate", path], check=True,
                                          capture_output=True, text=True).stdout)
            s = json.loads(subprocess.run([cli, "search", path, "--progress", "none"], check=True,
                                          capture_output=True, text=True).stdout)
            est, got = v["estimated_search_seconds"], s["seconds"]
            ratio = est / got
            worst = max(worst, ratio, 1.0 / ratio)
            print(f"{name:<48} {v['method']:<9} {v['grid_points']:>10.3g} {est:>11.4g} {got:>11.4g} {ratio:>7.2f}",
                  flush=True)
    print(f"worst ratio (either way): {worst:.2f} (target <= 3)")


if __name__ == "__main__":
    main()
