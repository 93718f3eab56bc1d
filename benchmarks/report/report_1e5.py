#!/usr/bin/python3
"""report.html of a job with more than 1e5 solutions: its size and the time
headless Chromium takes to load and draw it (not asserted; the figures to
quote). Sys H's kinematic job on a 0.01 m grid (about 2.2e5 solutions), its
search.sample raised to 1e5 so that results.json carries 1e5 solutions, no
refinement. Usage: benchmarks/report/report_1e5.py BUILD/limbmatch [RUNS]"""
import json
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

root = pathlib.Path(__file__).resolve().parents[2]
limbmatch = sys.argv[1] if len(sys.argv) > 1 else str(root / "build" / "limbmatch")
runs = int(sys.argv[2]) if len(sys.argv) > 2 else 3

job = json.load(open(root / "problems" / "sys_h_kinematic.json"))
job["search"]["position_step"] = 0.01
job["search"]["sample"] = 100000
job["refine"] = {"enabled": False}

with tempfile.TemporaryDirectory() as tmp:
    job_path, out = pathlib.Path(tmp) / "job.json", pathlib.Path(tmp) / "out"
    json.dump(job, open(job_path, "w"))
    start = time.monotonic()
    subprocess.run([limbmatch, "run", str(job_path), "--out", str(out), "--quiet"], check=True)
    run_seconds = time.monotonic() - start
    results = json.load(open(out / "results.json"))
    rebuild = []
    for _ in range(runs):
        start = time.monotonic()
        subprocess.run([limbmatch, "report", str(out)], check=True, capture_output=True)
        rebuild.append(time.monotonic() - start)
    browser = []
    for _ in range(runs):
        r = subprocess.run(["/usr/bin/python3", str(root / "tests" / "browser_report.py"), "--time", str(out)],
                           capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"the browser check failed: {r.stderr}")
        browser.append(float(r.stdout.split("chromium ")[1].split(" s")[0]))
    print(json.dumps({
        "solutions": results["search"]["solutions"],
        "sample": len(results["search"]["sample"]),
        "results_json_bytes": (out / "results.json").stat().st_size,
        "report_bytes": (out / "report.html").stat().st_size,
        "run_seconds": round(run_seconds, 2),
        "limbmatch_report_seconds_median": round(statistics.median(rebuild), 2),
        "chromium_seconds_median": round(statistics.median(browser), 2),
        "chromium_seconds": [round(b, 2) for b in browser],
    }, indent=2))
