#!/usr/bin/python3
"""report.html of a job with more than 1e5 solutions: its size and how long
headless Chromium takes to draw it (not asserted; the figures to quote).
Sys H's kinematic job on a 0.01 m grid (about 2.2e5 solutions), its
search.sample raised to 1e5 so that results.json carries 1e5 solutions, no
refinement.

The time is the page's own: performance.now() when the plots in view
have drawn (the page's data-render-ms, from navigation start, so HTML
parsing and the scripts' evaluation are in it; in Chromium's window of
1280 x 2400 px), and when every plot has (data-all-ms: the rest draw right
after, in the page's order), each run in a fresh Chromium over the
DevTools pipe (tests/chromium_pipe.py). Also: where that time goes (the
page's data-timing), the load average around the runs, and with --profile
Chromium's CPU profile of one more load, self time by function. The
renderer's main-thread CPU time (DevTools Performance.getMetrics:
TaskDuration, of it script, layout, style) says what the page costs when
the machine is shared and the wall time says how long a reader waits.

Beside it, under the same load and interleaved with it run by run, the
report of a small shipped job (`problems/sys_h_kinematic.json` as shipped:
what every report costs whatever its size), and any other page given with
--page (e.g. a copy of an earlier build's reports, to compare before and
after in one set of runs).

Usage: benchmarks/report/report_1e5.py BUILD/limbmatch [RUNS] [--dir DIR] [--profile]
       [--page [NAME=]FILE.html]... [--write]
(--write keeps the figures in benchmarks/report/results.json, which
benchmarks/results.md shows: `benchmarks/run --render-only` renders it)
(--dir keeps the run's results directory there and reuses it when it holds
results.json; the page is rebuilt by `limbmatch report` either way)."""
import collections
import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

root = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(root / "tests"))
import chromium_pipe  # noqa: E402

args = sys.argv[1:]
profile = "--profile" in args
keep = None
if "--dir" in args:
    keep = pathlib.Path(args[args.index("--dir") + 1])
    del args[args.index("--dir"):args.index("--dir") + 2]
extra = []
while "--page" in args:
    at = args.index("--page")
    name, _, file = args[at + 1].rpartition("=")  # [NAME=]FILE
    extra.append((name or file, pathlib.Path(file).resolve()))
    del args[at:at + 2]
write = "--write" in args
args = [a for a in args if a not in ("--profile", "--write")]
limbmatch = args[0] if args else str(root / "build" / "limbmatch")
runs = int(args[1]) if len(args) > 1 else 5

RENDERED = "document.documentElement.getAttribute('data-rendered')"


def load_once(binary, page, with_profile=False):
    with chromium_pipe.Chromium(binary) as browser:
        session = browser.open("about:blank")
        if with_profile:
            browser.send("Profiler.enable", session=session)
            browser.send("Profiler.setSamplingInterval", {"interval": 500}, session=session)
            browser.send("Profiler.start", session=session)
        cpu_before = browser.cpu_seconds()
        start = time.monotonic()
        browser.send("Page.navigate", {"url": "file://" + str(page)}, session=session)
        # performance.now() as the poll sees it: the older pages record no time of their own.
        seen = browser.wait_for(session, RENDERED + " && performance.now()", timeout=300, poll=0.01)
        wall = time.monotonic() - start
        h = lambda name: browser.evaluate(session, f"document.documentElement.getAttribute('{name}')")  # noqa: E731
        # data-render-ms: the plots in view drawn (what a reader waits for);
        # data-all-ms: every plot (the rest draw after, without a scroll).
        out = {"render_ms": float(h("data-render-ms") or seen or "nan"), "wall_s": wall,
               "all_ms": float(h("data-all-ms") or seen or "nan"),
               "rendered": h("data-rendered"), "errors": h("data-errors"),
               "timing": json.loads(h("data-timing") or "{}")}
        # The CPU time the load took, by process kind [s]: the work, whatever the load.
        cpu_after = browser.cpu_seconds()
        out["cpu_s"] = {k: round(v - cpu_before.get(k, 0.0), 2) for k, v in cpu_after.items()}
        if with_profile:
            out["profile"] = browser.send("Profiler.stop", session=session)["profile"]
        return out


def self_time(profile_json, top=25):
    """Self time (ms) by function and script, from the sampled CPU profile."""
    nodes = {n["id"]: n for n in profile_json["nodes"]}
    deltas = profile_json["timeDeltas"]
    by = collections.Counter()
    for sample, dt in zip(profile_json["samples"], deltas[1:] + [0]):
        f = nodes[sample]["callFrame"]
        url = f["url"].rsplit("/", 1)[-1][:30]
        by[f"{f['functionName'] or '(anonymous)'} {url}:{f['lineNumber']}"] += dt / 1000.0
    return [(k, round(v, 1)) for k, v in by.most_common(top)]


def main():
    binary = chromium_pipe.find_chromium()
    if binary is None:
        sys.exit("no chromium")
    with tempfile.TemporaryDirectory() as tmp:
        out = keep or pathlib.Path(tmp) / "out"
        run_seconds = None
        if not (out / "results.json").exists():
            job = json.load(open(root / "problems" / "sys_h_kinematic.json"))
            job["search"]["position_step"] = 0.01
            job["search"]["sample"] = 100000
            job["refine"] = {"enabled": False}
            job_path = pathlib.Path(tmp) / "job.json"
            json.dump(job, open(job_path, "w"))
            start = time.monotonic()
            subprocess.run([limbmatch, "run", str(job_path), "--out", str(out), "--quiet"], check=True)
            run_seconds = round(time.monotonic() - start, 2)
        results = json.load(open(out / "results.json"))
        rebuild = []
        for _ in range(max(1, runs // 5)):
            start = time.monotonic()
            subprocess.run([limbmatch, "report", str(out)], check=True, capture_output=True)
            rebuild.append(time.monotonic() - start)
        page = (out / "report.html").resolve()
        small = pathlib.Path(tmp) / "small"
        subprocess.run([limbmatch, "run", str(root / "problems" / "sys_h_kinematic.json"), "--out", str(small),
                        "--quiet"], check=True)
        pages = {"1e5": page, "small": (small / "report.html").resolve()}
        pages.update(dict(extra))
        load_before = os.getloadavg()
        # Interleaved: each run loads every page once, so they share the load.
        loads = {name: [] for name in pages}
        for _ in range(runs):
            for name, p in pages.items():
                loads[name].append(load_once(binary, p))
        load_after = os.getloadavg()
        for name, xs in loads.items():
            bad = [x for x in xs if x["errors"] != "0" or x["rendered"] in (None, "failed")]
            if bad:
                sys.exit(f"{name}: the page did not draw: {bad[0]}")

        def summary(p, xs):
            render = [x["render_ms"] for x in xs]
            median_run = sorted(xs, key=lambda x: x["render_ms"])[len(xs) // 2]
            return {
                "report_bytes": p.stat().st_size,
                "chromium_render_ms_median": round(statistics.median(render), 1),
                "chromium_render_ms": [round(r) for r in render],
                "chromium_all_drawn_ms_median": round(statistics.median(x["all_ms"] for x in xs), 1),
                "chromium_wall_s_median": round(statistics.median(x["wall_s"] for x in xs), 2),
                "page_timing_of_median_run": median_run["timing"],
                "cpu_s_median": {k: round(statistics.median(x["cpu_s"].get(k, 0.0) for x in xs), 2)
                                 for k in xs[0]["cpu_s"]},
                "renderer_cpu_s": [x["cpu_s"].get("renderer", 0.0) for x in xs],
            }
        report = {
            "solutions": results["search"]["solutions"],
            "sample": len(results["search"]["sample"]),
            "results_json_bytes": (out / "results.json").stat().st_size,
            "run_seconds": run_seconds,
            "limbmatch_report_seconds_median": round(statistics.median(rebuild), 2),
            "pages": {name: summary(pages[name], xs) for name, xs in loads.items()},
            "load_average_before": [round(v, 2) for v in load_before],
            "load_average_after": [round(v, 2) for v in load_after],
        }
        if profile:
            report["profile_self_ms"] = self_time(load_once(binary, page, True)["profile"])
        print(json.dumps(report, indent=2))
        if write:
            # For benchmarks/results.md (benchmarks/run --render-only renders it).
            commit = subprocess.run(["git", "-C", str(root), "rev-parse", "--short", "HEAD"],
                                    capture_output=True, text=True).stdout.strip()
            report.update(runs=runs, commit=commit,
                          date_utc=time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()))
            report.pop("profile_self_ms", None)
            (root / "benchmarks" / "report" / "results.json").write_text(json.dumps(report, indent=2) + "\n")


main()
