#!/usr/bin/env python3
"""Swings per second from Python (README "Python"), in one run, round by round:

- limbmatch.simulate() in a loop (one call per swing);
- limbmatch.simulate_many() on 1 and 2 threads (one call for the batch;
  also with every result's samples turned into numpy arrays);
- `limbmatch simulate FILE` started as a process per swing;
- the C++ swing itself (simulate_bench's BM_SysHSwing/bodies: a prepared
  system and a reused workspace on one thread).

Every Python figure is the Sys H swing of problems/sys_h_swing.json on the
body path (the command line's default), as simulate_bench's. Ratios are taken
pair by pair within a round, then median [min-max].

    /usr/bin/python3 benchmarks/harness/python_bench.py --build-dir build-bench [--rounds 5]

Prints one JSON document; nothing is asserted (timings never are).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def stats(xs):
    return {"median": statistics.median(xs), "min": min(xs), "max": max(xs), "n": len(xs)}


def rate(count, seconds):
    return count / seconds


def timed(fn):
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def cpp_swings_per_s(build_dir):
    program = os.path.join(build_dir, "benchmarks", "simulate_bench")
    done = subprocess.run([program, "--benchmark_format=json", "--benchmark_min_time=0.3",
                           "--benchmark_filter=^BM_SysHSwing/bodies$"],
                          capture_output=True, text=True, check=True)
    entry = json.loads(done.stdout)["benchmarks"][0]
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[entry["time_unit"]]
    return 1.0 / (entry["real_time"] * scale)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--build-dir", default=os.path.join(ROOT, "build"))
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--swings", type=int, default=4000, help="swings per Python measurement")
    p.add_argument("--process-swings", type=int, default=40, help="processes per round")
    args = p.parse_args()
    sys.path.insert(0, os.path.join(args.build_dir, "python"))
    import limbmatch

    problem = os.path.join(ROOT, "problems", "sys_h_swing.json")
    doc = json.load(open(problem))
    limb, scenario = doc["limb"], doc["scenario"]
    cli = os.path.join(args.build_dir, "limbmatch")
    limbs = [limb] * args.swings
    # Warm: the first call loads TBB's workers and the code.
    limbmatch.simulate_many(limbs[:100], scenario, threads=2)

    rounds = []
    for _ in range(args.rounds):
        r = {}
        r["cpp"] = cpp_swings_per_s(args.build_dir)

        def loop():
            for _ in range(args.swings // 4):
                limbmatch.simulate(limb, scenario)
        r["simulate_loop"] = rate(args.swings // 4, timed(loop))
        for threads in (1, 2):
            r[f"simulate_many_threads{threads}"] = rate(
                args.swings, timed(lambda: limbmatch.simulate_many(limbs, scenario,
                                                                   threads=threads)))
        r["simulate_many_threads2_samples"] = rate(args.swings, timed(
            lambda: [x.samples for x in limbmatch.simulate_many(limbs, scenario, threads=2)]))

        def processes():
            for _ in range(args.process_swings):
                subprocess.run([cli, "simulate", problem], stdout=subprocess.DEVNULL, check=True)
        r["process"] = rate(args.process_swings, timed(processes))
        rounds.append(r)
        print(json.dumps(r), file=sys.stderr, flush=True)

    out = {"swings": args.swings, "process_swings": args.process_swings, "rounds": rounds,
           "swings_per_s": {k: stats([r[k] for r in rounds]) for k in rounds[0]}}
    ratios = {}
    for k in ("simulate_loop", "simulate_many_threads1", "simulate_many_threads2",
              "simulate_many_threads2_samples"):
        ratios[f"{k}_vs_process"] = stats([r[k] / r["process"] for r in rounds])
        ratios[f"{k}_vs_cpp"] = stats([r[k] / r["cpp"] for r in rounds])
    # Against the C++ swing on as many threads (its one-thread rate, twice).
    ratios["simulate_many_threads2_vs_cpp_threads2"] = stats(
        [r["simulate_many_threads2"] / (2 * r["cpp"]) for r in rounds])
    out["ratios"] = ratios
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
