"""benchmarks/run: build in Release, run the micro-benchmarks, the paired
comparisons with the Python comparators, the answer checks, the scaling
measurements and the end-to-end case; write benchmarks/results.json,
benchmarks/results.md and benchmarks/plots/*.png.

Every figure is a median over repeats with its min-max; every ratio is taken
pair by pair (limbmatch and the comparator run back to back in one round) and
summarised the same way. Run with /usr/bin/python3 (Debian's numpy, scipy,
matplotlib).
"""
import argparse
import datetime
import json
import math
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
BENCH = HERE.parent
REPO = BENCH.parent
PY = "/usr/bin/python3"
JOBS = HERE / "jobs"

WANTED_TARGETS = ["limbmatch", "dynamics_bench", "refine_bench", "simulate_bench",
                  "enumerate_bench", "swing_scaling_bench", "search_scaling_bench",
                  "nearest_bench", "serve_load",
                  "_limbmatch"]  # the Python module (python_bench.py)
# Built but not Google Benchmark programs: serve_load is serve_bench.py's client.
NOT_GBENCH = {"limbmatch", "serve_load", "_limbmatch"}

# Answer checks (each tolerance with its reason).
# Final swing state against the tight (1e-13) reference, every component: a
# 1e-10 local tolerance over a few hundred steps leaves ~1e-9; 1e-8 rad is
# limbmatch's own verification threshold for angles.
SWING_STATE_TOL = 1e-8
# Event times: located to 1e-12 on the interpolant, whose own error at 1e-10 is
# ~1e-11 (DEPENDENCIES.md); 1e-8 s leaves room for the different steppers.
SWING_EVENT_TOL = 1e-8
# Refinement optimum, relative (the brief's figure); residuals must be tight.
REFINE_REL_TOL = 1e-6
REFINE_RESIDUAL_TOL = 1e-9


def log(*a):
    print("[benchmarks/run]", *a, file=sys.stderr, flush=True)


def run(cmd, timeout=None, check=True, **kw):
    log("$", " ".join(str(c) for c in cmd))
    p = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, timeout=timeout, **kw)
    if check and p.returncode != 0:
        raise RuntimeError(f"{cmd[0]} failed ({p.returncode}):\n{p.stderr[-2000:]}")
    return p


def stats(xs):
    xs = [x for x in xs if x is not None and math.isfinite(x)]
    if not xs:
        return None
    return {"median": statistics.median(xs), "min": min(xs), "max": max(xs), "n": len(xs)}


# ---------------------------------------------------------------- machine


def machine_info():
    info = {"date_utc": datetime.datetime.utcnow().replace(microsecond=0).isoformat() + "Z",
            "cores": os.cpu_count(), "platform": platform.platform(),
            "python": platform.python_version(), "load_average_start": os.getloadavg()}
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                info["cpu"] = line.split(":", 1)[1].strip()
                break
        for line in open("/proc/meminfo"):
            if line.startswith("MemTotal"):
                info["memory_kb"] = int(line.split()[1])
    except OSError:
        pass
    try:
        info["commit"] = run(["git", "-C", REPO, "rev-parse", "--short", "HEAD"]).stdout.strip()
        dirty = run(["git", "-C", REPO, "status", "--porcelain", "--untracked-files=no"]).stdout
        info["tree_modified"] = bool(dirty.strip())
    except Exception:  # not a git checkout
        pass
    try:
        import numpy
        import scipy
        info["numpy"], info["scipy"] = numpy.__version__, scipy.__version__
    except ImportError:
        pass
    return info


# ---------------------------------------------------------------- build


def build(build_dir, skip):
    if not skip:
        run(["cmake", "-S", REPO, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release"])
    help_text = run(["cmake", "--build", build_dir, "--target", "help"]).stdout
    present = [t for t in WANTED_TARGETS if re.search(rf"\b{t}\b", help_text)]
    if not skip:
        run(["cmake", "--build", build_dir, "-j2", "--target", *present], timeout=3600)
    return present


def bench_path(build_dir, name):
    return Path(build_dir) / "benchmarks" / name


# ---------------------------------------------------------------- Google Benchmark


def to_seconds(entry, key="real_time"):
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[entry.get("time_unit", "ns")]
    return entry[key] * scale


def cpu_seconds(entry):
    """CPU time of the benchmark's main thread (single-threaded cases only)."""
    return to_seconds(entry, "cpu_time")


def gbench(program, filt=None, repetitions=1, out=None, timeout=1800, extra=()):
    cmd = [program, "--benchmark_format=json", f"--benchmark_repetitions={repetitions}"]
    if filt:
        cmd.append(f"--benchmark_filter={filt}")
    cmd += list(extra)
    p = run(cmd, timeout=timeout)
    doc = json.loads(p.stdout)
    if out:
        Path(out).write_text(json.dumps(doc, indent=1))
    return doc


def iterations_by_name(doc):
    """run_name -> list of (seconds, entry) over the repetitions."""
    out = {}
    for b in doc.get("benchmarks", []):
        if b.get("run_type", "iteration") != "iteration" or b.get("error_occurred"):
            continue
        out.setdefault(b.get("run_name", b["name"]), []).append((to_seconds(b), b))
    return out


def summarise_micro(docs):
    rows = []
    for prog, doc in docs.items():
        for name, reps in iterations_by_name(doc).items():
            s = stats([t for t, _ in reps])
            rows.append({"program": prog, "name": name, "seconds": s,
                         "counters": {k: v for k, v in reps[-1][1].items()
                                      if isinstance(v, (int, float)) and k not in (
                                          "real_time", "cpu_time", "iterations", "repetitions",
                                          "repetition_index", "threads", "family_index",
                                          "per_family_instance_index")}})
    return rows


def python_json(args, timeout=3600):
    p = run([PY, *args], timeout=timeout)
    return json.loads(p.stdout)


# ---------------------------------------------------------------- paired rounds


SWING_FILTER = "^BM_SwingSysH/bodies:[01]/tol_exp:10/stepper:[012]$"
# Benchmark name -> variant label.
SWING_VARIANTS = {"bodies:0/tol_exp:10/stepper:0": "coefficients",
                  "bodies:1/tol_exp:10/stepper:0": "bodies",
                  "bodies:0/tol_exp:10/stepper:1": "coefficients_dopri5",
                  "bodies:1/tol_exp:10/stepper:1": "bodies_dopri5",
                  "bodies:0/tol_exp:10/stepper:2": "coefficients_bs",
                  "bodies:1/tol_exp:10/stepper:2": "bodies_bs"}
SWING_LABELS = {"coefficients": "coefficient path, DOP853",
                "bodies": "body path, DOP853",
                "coefficients_dopri5": "coefficient path, Odeint Dormand–Prince 5(4)",
                "bodies_dopri5": "body path, Odeint Dormand–Prince 5(4)",
                "coefficients_bs": "coefficient path, Odeint Bulirsch–Stoer",
                "bodies_bs": "body path, Odeint Bulirsch–Stoer"}
REFINE_FILTER = "^BM_RefineMinMassSlsqp$"
COUNT_STEPS = [(5000, 0.005, 3), (2000, 0.002, 1)]  # (um, m, numpy repeats)


def paired_rounds(build_dir, rounds, present):
    swing_prog = bench_path(build_dir, "swing_scaling_bench")
    refine_prog = bench_path(build_dir, "refine_bench")
    search_prog = bench_path(build_dir, "search_scaling_bench")
    count_filter = "^BM_CountKinematic/step_um:(%s)/threads:[12]/real_time$" % "|".join(
        str(um) for um, _, _ in COUNT_STEPS)
    out = {"swing": [], "refine": [], "count": []}
    for r in range(rounds):
        log(f"paired round {r + 1}/{rounds}")
        if "swing_scaling_bench" in present:
            doc = gbench(swing_prog, SWING_FILTER)
            py = python_json([BENCH / "compare" / "swing_scipy.py", "--repeats", "5"])
            entry = {"scipy": statistics.median(py["seconds"]),
                     "scipy_cpu": statistics.median(py["cpu_seconds"]), "scipy_answer": py,
                     "wall": {}, "cpu": {}, "counters": {}}
            for name, [(t, e)] in iterations_by_name(doc).items():
                label = SWING_VARIANTS.get(name.split("/", 1)[1])
                if label:
                    entry["wall"][label] = t
                    entry["cpu"][label] = cpu_seconds(e)
                    entry["counters"][label] = e
            out["swing"].append(entry)
        if "refine_bench" in present:
            doc = gbench(refine_prog, REFINE_FILTER)
            [(t, e)] = next(iter(iterations_by_name(doc).values()))
            py = python_json([BENCH / "compare" / "refine_scipy.py", "--repeats", "20"])
            out["refine"].append({"nlopt_slsqp": t, "nlopt_slsqp_cpu": cpu_seconds(e), "counters": e,
                                  "scipy": statistics.median(py["seconds"]),
                                  "scipy_cpu": statistics.median(py["cpu_seconds"]),
                                  "scipy_answer": py})
        if "search_scaling_bench" in present:
            doc = gbench(search_prog, count_filter)
            reps = iterations_by_name(doc)
            entry = {}
            for um, step, nrep in COUNT_STEPS:
                job = JOBS / f"sys_h_kinematic_{um // 1000}mm.json"
                py = python_json([BENCH / "compare" / "count_numpy.py", job, "--step", step,
                                  "--repeats", nrep])
                cpp = {th: reps[f"BM_CountKinematic/step_um:{um}/threads:{th}/real_time"][0]
                       for th in (1, 2)}
                entry[um] = {"threads1": cpp[1][0], "threads2": cpp[2][0],
                             "solutions": cpp[2][1]["solutions"],
                             "solutions_threads1": cpp[1][1]["solutions"],
                             "numpy": statistics.median(py["seconds"]), "numpy_answer": py}
            out["count"].append(entry)
    return out


# ---------------------------------------------------------------- memory


def max_rss_kb(cmd, timeout=3600):
    t0 = time.perf_counter()
    p = run(["/usr/bin/time", "-v", *cmd], timeout=timeout, check=False)
    wall = time.perf_counter() - t0
    m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", p.stderr)
    return (int(m.group(1)) if m else None), wall, p


def memory_scaling(build_dir, present):
    out = {"count": [], "search": []}
    if "search_scaling_bench" in present:
        for um in (20000, 10000, 5000, 4000, 2000, 1000):
            rss, wall, p = max_rss_kb([bench_path(build_dir, "search_scaling_bench"),
                                       f"--benchmark_filter=^BM_CountKinematic/step_um:{um}/threads:2/",
                                       "--benchmark_min_time=0.01", "--benchmark_format=json"])
            doc = json.loads(p.stdout) if p.returncode == 0 else {}
            b = (doc.get("benchmarks") or [{}])[0]
            out["count"].append({"step_um": um, "max_rss_kb": rss, "tuples": b.get("tuples"),
                                 "solutions": b.get("solutions")})
    cli = Path(build_dir) / "limbmatch"
    for mm in (20, 10, 8, 6, 5, 4):
        job = JOBS / f"sys_h_kinematic_{mm}mm.json"
        rss, wall, p = max_rss_kb([cli, "search", job, "--threads", "2"])
        summary = json.loads(p.stdout) if p.returncode == 0 else {}
        out["search"].append({"step_mm": mm, "max_rss_kb": rss, "wall_seconds": wall,
                              "tuples": summary.get("points"),
                              "solutions": summary.get("solutions"), "exit": p.returncode})
    return out


# ---------------------------------------------------------------- end to end


def run_phases(doc):
    """The phase times of a results document: its top-level `seconds` object
    (phase -> seconds) if it has one, else every top-level numeric field whose
    name mentions seconds or time."""
    if isinstance(doc.get("seconds"), dict):
        return {k: v for k, v in doc["seconds"].items() if isinstance(v, (int, float))}
    return {k: v for k, v in doc.items() if isinstance(v, (int, float)) and not isinstance(v, bool)
            and re.search(r"second|time", k, re.I)}


def end_to_end(build_dir, rounds):
    cli = Path(build_dir) / "limbmatch"
    job = REPO / "problems" / "sys_h_kinematic.json"
    probe = run([cli, "run", "--help"], check=False)
    if probe.returncode != 0 or "--out" not in probe.stdout:
        return {"available": False,
                "reason": "`limbmatch run JOB --out DIR` is not available in this build "
                          "(`limbmatch run --help` does not describe it)"}
    walls, phases, last = [], [], None
    for _ in range(rounds):
        out_dir = Path(tempfile.mkdtemp(prefix="limbmatch-bench-run-"))
        try:
            t0 = time.perf_counter()
            p = run([cli, "run", job, "--out", out_dir], check=False, timeout=600)
            walls.append(time.perf_counter() - t0)
            last = p.returncode
            res = out_dir / "results.json"
            if res.exists():
                phases.append(run_phases(json.loads(res.read_text())))
        finally:
            shutil.rmtree(out_dir, ignore_errors=True)
    phase_stats = {}
    for k in (phases[0] if phases else {}):
        phase_stats[k] = stats([p.get(k) for p in phases])
    return {"available": True, "exit": last, "wall": stats(walls), "phases": phase_stats}


STARTUP_RUNS = 60


def child_cpu(cmd):
    """CPU seconds (user + system) of one child process, from wait4's rusage."""
    with open(os.devnull, "wb") as null:
        proc = subprocess.Popen([str(c) for c in cmd], stdout=null, stderr=null)
        _, status, ru = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    return ru.ru_utime + ru.ru_stime, ru.ru_minflt, proc.returncode


def startup(build_dir, runs=STARTUP_RUNS):
    """Start-up as a process: `limbmatch simulate problems/sys_h_swing.json` and
    `limbmatch --version`, CPU of each child (getrusage via wait4), many runs;
    the dynamic loader's own count of relocations (LD_DEBUG=statistics) and the
    shared libraries the program loads (ldd)."""
    cli = Path(build_dir).resolve() / "limbmatch"
    if not cli.exists():
        return None
    cases = {"simulate": [cli, "simulate", REPO / "problems" / "sys_h_swing.json"],
             "version": [cli, "--version"]}
    out = {"runs": runs, "load_average": os.getloadavg()}
    for name, cmd in cases.items():
        cpu, faults, codes = [], [], set()
        for _ in range(runs):
            c, f, rc = child_cpu(cmd)
            cpu.append(c)
            faults.append(f)
            codes.add(rc)
        out[name] = {"cpu_s": stats(cpu), "minor_faults": stats(faults), "exit_codes": sorted(codes)}
    env = dict(os.environ, LD_DEBUG="statistics")
    p = subprocess.run([str(cli), "--version"], capture_output=True, text=True, env=env)
    m = re.search(r"final number of relocations:\s*(\d+)", p.stderr)
    out["relocations"] = int(m.group(1)) if m else None
    p = subprocess.run(["ldd", str(cli)], capture_output=True, text=True)
    out["shared_libraries"] = [line.split()[0] for line in p.stdout.splitlines()
                               if line.strip() and "vdso" not in line]
    return out


def bound_figures(fig):
    """The swing's compute bound, RHS cost x RHS evaluations, in wall and CPU time."""
    for path in ("coefficients", "bodies"):
        ev = fig.get(f"swing_{path}_rhs_evaluations")
        for kind in ("", "_cpu"):
            cost = fig.get(f"rhs_{path}{kind}_s")
            if cost and ev:
                fig[f"swing_{path}_bound{kind}_s"] = cost["median"] * ev
            # The same at the RHS's latency (BM_Rhs*Chained): the bound of a
            # chain of evaluations, as an integrator's stages are.
            cost = fig.get(f"rhs_chained_{path}{kind}_s")
            if cost and ev:
                fig[f"swing_{path}_latency_bound{kind}_s"] = cost["median"] * ev


def perf_top(cmd, sort="sym", top=10, repeat=1):
    """Where the CPU goes: `perf record` of cmd (run `repeat` times), the top
    entries of `perf report --sort SORT` as (percent, name); None without perf."""
    if not shutil.which("perf"):
        return None
    data = Path(tempfile.mkdtemp(prefix="limbmatch-perf-")) / "perf.data"
    try:
        script = " ; ".join([" ".join(f"'{c}'" for c in cmd) + " >/dev/null 2>&1"] * repeat)
        p = subprocess.run(["perf", "record", "-q", "-F", "5000", "-o", str(data), "--", "sh", "-c",
                            script], capture_output=True, text=True)
        if p.returncode != 0 or not data.exists():
            return None
        p = subprocess.run(["perf", "report", "-i", str(data), "--no-children", "--sort", sort,
                            "--stdio", "-g", "none"], capture_output=True, text=True)
        rows = []
        for line in p.stdout.splitlines():
            m = re.match(r"\s*([0-9.]+)%\s+(.*\S)", line)
            if m and not line.lstrip().startswith("#"):
                name = re.sub(r"^\[[.k]\]\s*", "", m.group(2))
                rows.append((float(m.group(1)), name[:110]))
        return rows[:top]
    finally:
        shutil.rmtree(data.parent, ignore_errors=True)


def profiles(build_dir, present):
    """The profiles that explain the swing, verified-swing and start-up figures."""
    out = {}
    b = Path(build_dir).resolve()
    if "swing_scaling_bench" in present:
        prog = bench_path(build_dir, "swing_scaling_bench")
        out["swing_coefficients"] = perf_top(
            [prog, "--benchmark_filter=^BM_SwingSysH/bodies:0/tol_exp:10/stepper:0$",
             "--benchmark_min_time=1"])
        out["verified_swings_threads2"] = perf_top(
            [prog, "--benchmark_filter=^BM_VerifiedSwings/threads:2", "--benchmark_min_time=1"])
    if (b / "limbmatch").exists():
        cmd = [b / "limbmatch", "simulate", REPO / "problems" / "sys_h_swing.json"]
        out["startup_simulate_dso"] = perf_top(cmd, sort="dso", top=8, repeat=30)
        out["startup_simulate"] = perf_top(cmd, sort="dso,sym", top=12, repeat=30)
    return out


# ---------------------------------------------------------------- analysis


def fit_exponent(xs, ys):
    lx = [math.log(x) for x in xs]
    ly = [math.log(y) for y in ys]
    mx, my = statistics.mean(lx), statistics.mean(ly)
    sxx = sum((a - mx) ** 2 for a in lx)
    slope = sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sxx
    return slope, my - slope * mx


def scaling_from_micro(doc):
    """Per case and thread count: (tuples, median seconds, reps) over grid sizes."""
    cases = {}
    for name, reps in iterations_by_name(doc).items():
        m = re.match(r"(BM_\w+)/step_um:(\d+)/threads:(\d+)", name)
        if not m:
            continue
        case, um, th = m.group(1), int(m.group(2)), int(m.group(3))
        cases.setdefault(case, {}).setdefault(th, []).append({
            "step_um": um, "tuples": reps[0][1]["tuples"], "solutions": reps[0][1]["solutions"],
            "seconds": stats([t for t, _ in reps]), "reps": [t for t, _ in reps]})
    for case in cases.values():
        for th in case:
            case[th].sort(key=lambda r: r["tuples"])
    return cases


def speedup(reps1, reps2):
    """Ratio of medians, and min-max of the repetition-by-repetition ratios."""
    pairs = [a / b for a, b in zip(reps1, reps2) if b > 0]
    return {"median_ratio": statistics.median(reps1) / statistics.median(reps2),
            "pairs": stats(pairs)}


def analyse(micro_docs, rounds, memory, e2e, brute_1mm, tight_py):
    res = {"checks": [], "figures": {}}
    checks, fig = res["checks"], res["figures"]

    def check(name, ok, detail):
        checks.append({"check": name, "passed": bool(ok), "detail": detail})

    # ---- swing
    if rounds["swing"]:
        sw = rounds["swing"]
        fig["swing_scipy_s"] = stats([r["scipy"] for r in sw])
        fig["swing_scipy_cpu_s"] = stats([r["scipy_cpu"] for r in sw])
        for label in SWING_LABELS:
            if all(label in r["wall"] for r in sw):
                fig[f"swing_{label}_s"] = stats([r["wall"][label] for r in sw])
                fig[f"swing_{label}_cpu_s"] = stats([r["cpu"][label] for r in sw])
                fig[f"swing_ratio_{label}"] = stats([r["scipy"] / r["wall"][label] for r in sw])
                fig[f"swing_ratio_cpu_{label}"] = stats([r["scipy_cpu"] / r["cpu"][label] for r in sw])
        last = sw[-1]
        py = last["scipy_answer"]
        fig["scipy_rhs_evaluations"] = py["rhs_evaluations"]
        ref = tight_py["final"]
        comps = ("theta1", "phi", "theta1_rate", "phi_rate")
        for label, c in last["counters"].items():
            fig[f"swing_{label}_rhs_evaluations"] = c["rhs_evaluations"]
            fig[f"swing_{label}_steps"] = c["steps"]
            dev = max(abs(c["final_" + k] - ref[k]) for k in comps)
            check(f"swing final state, limbmatch {SWING_LABELS[label]} vs tight reference",
                  dev <= SWING_STATE_TOL, f"max |difference| {dev:.3g} (tolerance {SWING_STATE_TOL:g})")
            n = int(c["events"])
            kinds_ok = n == len(py["events"]) and all(
                (c[f"event{i}_lock"] == 1.0) == (py["events"][i]["kind"] == "knee_lock")
                for i in range(min(n, 8)))
            dt = max([abs(c[f"event{i}_t"] - py["events"][i]["t"]) for i in range(min(n, 8))] or [0])
            check(f"swing samples, limbmatch {SWING_LABELS[label]} vs scipy (the same file's)",
                  c.get("samples") == py.get("samples"),
                  f"{c.get('samples', 0):.0f} vs {py.get('samples')}")
            check(f"swing events, limbmatch {SWING_LABELS[label]} vs scipy",
                  kinds_ok and dt <= SWING_EVENT_TOL,
                  f"{n} events vs {len(py['events'])}, max |dt| {dt:.3g} s (tolerance {SWING_EVENT_TOL:g})")
        dev = max(abs(py["final"][k] - ref[k]) for k in comps)
        check("swing final state, scipy comparator vs tight reference", dev <= SWING_STATE_TOL,
              f"max |difference| {dev:.3g} (tolerance {SWING_STATE_TOL:g})")

    # micro-benchmarks of the swing program: RHS cost, tight C++ run, throughput
    sdoc = micro_docs.get("swing_scaling_bench")
    if sdoc:
        reps = iterations_by_name(sdoc)
        for key, name in (("rhs_coefficients_s", "BM_RhsCoefficients"), ("rhs_bodies_s", "BM_RhsBodies"),
                          ("rhs_chained_coefficients_s", "BM_RhsCoefficientsChained"),
                          ("rhs_chained_bodies_s", "BM_RhsBodiesChained")):
            if name in reps:
                fig[key] = stats([t for t, _ in reps[name]])
                # CPU too: on a loaded machine the wall time also counts the waits.
                fig[key.replace("_s", "_cpu_s")] = stats([cpu_seconds(e) for _, e in reps[name]])
        tight = next((v for n, v in reps.items() if n.startswith("BM_SwingSysHTight")), None)
        if tight:
            c = tight[-1][1]
            dev = max(abs(c["final_" + k] - tight_py["final"][k]) for k in (
                "theta1", "phi", "theta1_rate", "phi_rate"))
            check("tight references agree (limbmatch bodies 1e-13 vs scipy 1e-13)", dev <= 1e-10,
                  f"max |difference| {dev:.3g} (tolerance 1e-10: both at 1e-13, the reference "
                  "is good to well below the 1e-8 check)")
        for th in (1, 2):
            name = f"BM_VerifiedSwings/threads:{th}/real_time"
            if name in reps:
                per = [e["designs"] / t for t, e in reps[name]]
                fig[f"verified_swings_per_s_threads{th}"] = stats(per)
                fig[f"verified_swings_reps_threads{th}"] = [t for t, _ in reps[name]]
                e = reps[name][-1][1]
                check(f"verified swings on {th} thread(s): every twin verified",
                      e["verified"] == e["designs"], f"{int(e['verified'])}/{int(e['designs'])}")
                check(f"verified swings on {th} thread(s): same bits as the serial run",
                      e["mismatches_vs_serial"] == 0, f"{int(e['mismatches_vs_serial'])} differ")
        if "verified_swings_reps_threads1" in fig and "verified_swings_reps_threads2" in fig:
            fig["verified_swings_speedup"] = speedup(fig.pop("verified_swings_reps_threads1"),
                                                     fig.pop("verified_swings_reps_threads2"))
        bound_figures(fig)

    # ---- refinement
    if rounds["refine"]:
        rf = rounds["refine"]
        fig["refine_slsqp_s"] = stats([r["nlopt_slsqp"] for r in rf])
        fig["refine_scipy_s"] = stats([r["scipy"] for r in rf])
        fig["refine_ratio"] = stats([r["scipy"] / r["nlopt_slsqp"] for r in rf])
        fig["refine_slsqp_cpu_s"] = stats([r["nlopt_slsqp_cpu"] for r in rf])
        fig["refine_scipy_cpu_s"] = stats([r["scipy_cpu"] for r in rf])
        fig["refine_ratio_cpu"] = stats([r["scipy_cpu"] / r["nlopt_slsqp_cpu"] for r in rf])
        c, py = rf[-1]["counters"], rf[-1]["scipy_answer"]
        fig["refine_mass_kg"] = {"limbmatch": c["mass_kg"], "scipy": py["mass_kg"]}
        rel = abs(c["mass_kg"] - py["mass_kg"]) / abs(py["mass_kg"])
        check("refinement optimum, NLopt SLSQP vs scipy SLSQP", rel <= REFINE_REL_TOL and
              c["converged"] == 1.0 and py["success"],
              f"{c['mass_kg']:.12g} kg vs {py['mass_kg']:.12g} kg, relative {rel:.3g} "
              f"(tolerance {REFINE_REL_TOL:g})")
        check("refinement residuals", c["residual"] <= REFINE_RESIDUAL_TOL and
              py["max_residual"] <= REFINE_RESIDUAL_TOL and py["max_violation"] <= 1e-9,
              f"limbmatch {c['residual']:.3g}, scipy {py['max_residual']:.3g} "
              f"(violation {py['max_violation']:.3g})")
    rdoc = micro_docs.get("refine_bench")
    if rdoc:
        for name, reps in iterations_by_name(rdoc).items():
            fig["refine_micro_" + name] = stats([t for t, _ in reps])
    # ---- the nearest level (nearest_bench: one budget, the job's sweep)
    ndoc = micro_docs.get("nearest_bench")
    if ndoc:
        for name, reps in iterations_by_name(ndoc).items():
            last = reps[-1][1]
            fig["nearest_" + name.split("/")[0]] = {"seconds": stats([t for t, _ in reps]),
                                      **{k: last.get(k) for k in ("budgets", "evaluations", "swings")}}

    # ---- counting
    if rounds["count"]:
        for um, _, _ in COUNT_STEPS:
            rs = [r[um] for r in rounds["count"]]
            fig[f"count_{um}um"] = {
                "threads1_s": stats([r["threads1"] for r in rs]),
                "threads2_s": stats([r["threads2"] for r in rs]),
                "numpy_s": stats([r["numpy"] for r in rs]),
                "ratio_threads1": stats([r["numpy"] / r["threads1"] for r in rs]),
                "ratio_threads2": stats([r["numpy"] / r["threads2"] for r in rs]),
                "solutions": rs[-1]["solutions"], "tuples": rs[-1]["numpy_answer"]["tuples"]}
            same = all(r["solutions"] == r["numpy_answer"]["solutions"] ==
                       r["solutions_threads1"] for r in rs)
            check(f"count at {um / 1000:g} mm: limbmatch (1 and 2 threads) = numpy brute force", same,
                  f"{int(rs[-1]['solutions'])} vs {rs[-1]['numpy_answer']['solutions']}")

    qdoc = micro_docs.get("search_scaling_bench")
    if qdoc:
        sc = scaling_from_micro(qdoc)
        res["scaling"] = sc
        for case in ("BM_CountKinematic", "BM_SearchKinematic"):
            if case not in sc:
                continue
            for th, rows in sc[case].items():
                rows_fit = [r for r in rows if r["seconds"]]
                if len(rows_fit) >= 4:
                    k, _ = fit_exponent([r["tuples"] for r in rows_fit],
                                        [r["seconds"]["median"] for r in rows_fit])
                    fig[f"{case}_exponent_threads{th}"] = k
            if 1 in sc[case] and 2 in sc[case]:
                big1, big2 = sc[case][1][-1], sc[case][2][-1]
                fig[f"{case}_speedup"] = dict(speedup(big1["reps"], big2["reps"]),
                                              step_um=big1["step_um"])
                fig[f"{case}_speedups_by_size"] = [
                    dict(speedup(a["reps"], b["reps"]), step_um=a["step_um"])
                    for a, b in zip(sc[case][1], sc[case][2])]
            # every thread count and size gives the same count
            sols = {}
            for th, rows in sc[case].items():
                for r in rows:
                    sols.setdefault(r["step_um"], set()).add(r["solutions"])
            check(f"{case}: same solutions on 1 and 2 threads at every size",
                  all(len(v) == 1 for v in sols.values()), f"{len(sols)} sizes")
        if "BM_CountKinematic" in sc:
            one = [r for r in sc["BM_CountKinematic"].get(2, []) if r["step_um"] == 1000]
            if one:
                fig["count_1mm_threads2_s"] = one[0]["seconds"]
                fig["count_1mm_solutions"] = one[0]["solutions"]
                fig["count_1mm_tuples"] = one[0]["tuples"]
                if brute_1mm:
                    fig["count_1mm_numpy_s"] = brute_1mm["seconds"][0]
                    fig["count_1mm_brute"] = brute_1mm["solutions"]
                    check("count at 1 mm: limbmatch = numpy brute force over every tuple",
                          one[0]["solutions"] == brute_1mm["solutions"],
                          f"{int(one[0]['solutions'])} vs {brute_1mm['solutions']} "
                          f"({brute_1mm['tuples']:.3g} tuples)")
        for name, reps in iterations_by_name(qdoc).items():
            if name.startswith("BM_GridMethodKinematic"):
                e = reps[0][1]
                fig.setdefault("grid_method", []).append(
                    {"name": name, "points": e["points"], "solutions": e["solutions"],
                     "seconds": stats([t for t, _ in reps])})

    # count via the CLI (search visits every solution) against the counting engine
    if memory.get("search") and qdoc:
        sc = res.get("scaling", {})
        by_step = {r["step_um"]: r["solutions"] for rows in sc.get("BM_CountKinematic", {}).values()
                   for r in rows}
        for m in memory["search"]:
            um = m["step_mm"] * 1000
            if um in by_step and m["solutions"] is not None:
                check(f"`limbmatch search` at {m['step_mm']} mm = count_solutions",
                      m["solutions"] == by_step[um], f"{m['solutions']} vs {int(by_step[um])}")
    res["memory"] = memory
    res["end_to_end"] = e2e
    return res


# ---------------------------------------------------------------- plots


def plots(res, out_dir):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        log("matplotlib missing: no plots")
        return []
    out_dir.mkdir(parents=True, exist_ok=True)
    made = []
    sc = res.get("scaling", {})
    if sc:
        fig, ax = plt.subplots(figsize=(6.4, 4.4))
        for case, label in (("BM_CountKinematic", "count (exact, intervals)"),
                            ("BM_SearchKinematic", "search (visits every solution)")):
            for th, rows in sorted(sc.get(case, {}).items()):
                xs = [r["tuples"] for r in rows]
                ys = [r["seconds"]["median"] for r in rows]
                lo = [r["seconds"]["median"] - r["seconds"]["min"] for r in rows]
                hi = [r["seconds"]["max"] - r["seconds"]["median"] for r in rows]
                k = res["figures"].get(f"{case}_exponent_threads{th}")
                ax.errorbar(xs, ys, yerr=[lo, hi], marker="o", capsize=3,
                            label=f"{label}, {th} thread{'s' if th > 1 else ''}"
                                  + (f": t ~ N^{k:.2f}" if k is not None else ""))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("position tuples on the grid N")
        ax.set_ylabel("wall time [s] (median, min-max)")
        ax.set_title("Sys H kinematic search against grid size")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
        fig.tight_layout()
        p = out_dir / "scaling_time.png"
        fig.savefig(p, dpi=120)
        plt.close(fig)
        made.append(p)

    f = res["figures"]
    bars = []
    for key, label in (("BM_CountKinematic_speedup", "count"), ("BM_SearchKinematic_speedup", "search"),
                       ("verified_swings_speedup", "verified swings")):
        if key in f:
            s = f[key]
            extra = f" ({s['step_um'] / 1000:g} mm)" if "step_um" in s else ""
            bars.append((label + extra, s["median_ratio"], s["pairs"]))
    if bars:
        fig, ax = plt.subplots(figsize=(6.4, 4.0))
        xs = range(len(bars))
        ax.bar(xs, [b[1] for b in bars], color="tab:blue")
        ax.errorbar(xs, [b[1] for b in bars],
                    yerr=[[max(0, b[1] - b[2]["min"]) for b in bars],
                          [max(0, b[2]["max"] - b[1]) for b in bars]], fmt="none", ecolor="k",
                    capsize=4)
        ax.axhline(1.8, color="tab:red", ls="--", label="target 1.8x")
        ax.axhline(2.0, color="grey", ls=":", label="ideal 2x")
        ax.set_xticks(list(xs))
        ax.set_xticklabels([b[0] for b in bars], fontsize=8)
        ax.set_ylabel("speed-up, 1 -> 2 threads")
        ax.set_title("Thread scaling (ratio of medians; bars: min-max of pairs)")
        ax.legend(fontsize=8)
        fig.tight_layout()
        p = out_dir / "scaling_threads.png"
        fig.savefig(p, dpi=120)
        plt.close(fig)
        made.append(p)

    mem = res.get("memory", {})
    if mem.get("count") or mem.get("search"):
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        for key, label in (("count", "count_solutions (benchmark process)"),
                           ("search", "`limbmatch search` (CLI process)")):
            rows = [r for r in mem.get(key, []) if r.get("max_rss_kb") and r.get("tuples")]
            if rows:
                ax.plot([r["tuples"] for r in rows], [r["max_rss_kb"] / 1024 for r in rows],
                        marker="o", label=label)
        ax.set_xscale("log")
        ax.set_xlabel("position tuples on the grid N")
        ax.set_ylabel("peak RSS [MiB] (/usr/bin/time -v)")
        ax.set_title("Peak memory against grid size")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        p = out_dir / "scaling_memory.png"
        fig.savefig(p, dpi=120)
        plt.close(fig)
        made.append(p)
    return made


# ---------------------------------------------------------------- report


def fmt_t(s):
    if s is None:
        return "n/a"
    x = s["median"] if isinstance(s, dict) else s
    for unit, k in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6), ("ns", 1e-9)):
        if x >= k:
            break
    if isinstance(s, dict):
        return f"{s['median'] / k:.3g} {unit} [{s['min'] / k:.3g}–{s['max'] / k:.3g}]"
    return f"{x / k:.3g} {unit}"


def fmt_r(s, suffix="×"):
    if s is None:
        return "n/a"
    return f"{s['median']:.3g}{suffix} [{s['min']:.3g}–{s['max']:.3g}]"


def verdict(ok):
    """'met' / 'missed' for one figure, or for several [(name, ok), ...] one each."""
    if isinstance(ok, list):
        return "; ".join(f"{name} {verdict(v)}" for name, v in ok)
    return "met" if ok else "**missed**"


def report_page_md():
    """The report page's figures, measured apart by benchmarks/report/report_1e5.py
    --write (headless Chromium; not part of this harness's run) and kept in
    benchmarks/report/results.json."""
    path = REPO / "benchmarks" / "report" / "results.json"
    if not path.exists():
        return []
    doc = json.loads(path.read_text())
    L = ["\n## Report page (`benchmarks/report/report_1e5.py --write`, headless Chromium)\n",
         f"Measured {doc.get('date_utc', '?')}, commit {doc.get('commit', '?')}: "
         f"{doc['solutions']} solutions, a {doc['results_json_bytes'] / 1e6:.0f} MB results.json; "
         f"each page loaded {doc['runs']} times in a fresh Chromium (1280 × 2400 px), the pages "
         "interleaved run by run; medians, the runs in brackets. Load average "
         f"{doc['load_average_before'][0]:.2f} before, {doc['load_average_after'][0]:.2f} after. "
         "Target: the 1e5 report drawn in under 3 s, every plot (reported, not asserted).\n",
         "| page | size | plots in view drawn [ms] | every plot drawn [ms] | renderer CPU [s] | |",
         "|---|---|---|---|---|---|"]
    for name, p in doc["pages"].items():
        # Judged on every plot drawn, the stricter of the two times.
        ok = p.get("chromium_all_drawn_ms_median", p["chromium_render_ms_median"]) < 3000
        judged = name == "1e5" or name.startswith("1e5 (now")
        L.append(f"| {name} | {p['report_bytes'] / 1e6:.2f} MB | {p['chromium_render_ms_median']:.0f} "
                 f"[{', '.join(str(x) for x in p['chromium_render_ms'])}] | "
                 f"{p.get('chromium_all_drawn_ms_median', float('nan')):.0f} | "
                 f"{p['cpu_s_median'].get('renderer', float('nan')):.2f} "
                 f"[{', '.join(f'{x:.2f}' for x in p.get('renderer_cpu_s', []))}] | "
                 f"{verdict(ok) if judged else ''} |")
    return L


def report_md(info, res, rounds_n, reps, plot_files):
    f = res["figures"]
    L = []
    L.append("# limbmatch benchmark results\n")
    L.append(f"Machine: {info.get('cpu', '?')}, {info.get('cores')} cores, "
             f"{info.get('memory_kb', 0) / 1048576:.1f} GiB; {info.get('platform')}; "
             f"numpy {info.get('numpy')}, scipy {info.get('scipy')}. "
             f"Date (UTC): {info['date_utc']}. Commit {info.get('commit', '?')}"
             f"{' (tree modified)' if info.get('tree_modified') else ''}. "
             f"Load average at start {info['load_average_start'][0]:.2f}, "
             f"at end {info.get('load_average_end', [float('nan')])[0]:.2f} "
             "(the machine is shared: read the min–max).\n")
    L.append(f"Times: median [min–max] over {reps} Google Benchmark repetitions or {rounds_n} "
             "paired rounds; ratios: comparator ÷ limbmatch, taken pair by pair within one round "
             "(back-to-back runs), then median [min–max]. Produced by `benchmarks/run`.\n")

    L.append("## Cases and targets\n")
    L.append("| case | limbmatch | comparator | ratio | target | |")
    L.append("|---|---|---|---|---|---|")

    def row(case, ours, theirs, ratio, target, ok):
        L.append(f"| {case} | {ours} | {theirs} | {ratio} | {target} | "
                 f"{'' if ok is None else verdict(ok)} |")

    swing_file = "`problems/sys_h_swing.json` as shipped (Sys H 2 s, knee lock, inelastic wall, " \
                 "201 samples, rtol = atol = 1e-10)"
    for label, text in SWING_LABELS.items():
        if f"swing_{label}_s" not in f:
            continue
        # The coefficient path's DOP853 swing carries the ratio target.
        want = 300 if label == "coefficients" else 200
        ok = [("time", f[f"swing_{label}_s"]["median"] <= 75e-6),
              ("ratio", f[f"swing_ratio_{label}"]["median"] >= want)]
        row(f"Swing, {swing_file}, {text}, 1 thread",
            f"wall {fmt_t(f[f'swing_{label}_s'])}; CPU {fmt_t(f[f'swing_{label}_cpu_s'])}",
            f"scipy DOP853 on the same file (swing_scipy.py) wall {fmt_t(f['swing_scipy_s'])}; "
            f"CPU {fmt_t(f['swing_scipy_cpu_s'])}",
            f"wall {fmt_r(f[f'swing_ratio_{label}'])}; CPU {fmt_r(f[f'swing_ratio_cpu_{label}'])}",
            f"≤ 75 µs; ≥ {want}×", ok)
    for path, text in (("coefficients", "coefficient path"), ("bodies", "body path")):
        cost, ev = f.get(f"rhs_{path}_s"), f.get(f"swing_{path}_rhs_evaluations")
        bound, t = f.get(f"swing_{path}_bound_s"), f.get(f"swing_{path}_s")
        cost_cpu, bound_cpu = f.get(f"rhs_{path}_cpu_s"), f.get(f"swing_{path}_bound_cpu_s")
        if cost and ev and bound and t:
            ratio = t["median"] / bound
            ours = f"wall {fmt_t(cost)} × {ev:.0f} = {fmt_t(bound)}"
            ratios = f"swing ÷ bound: wall {ratio:.2g}"
            if cost_cpu and bound_cpu:
                # CPU against CPU: the wall times of a loaded machine count its waits.
                ratio = f[f"swing_{path}_cpu_s"]["median"] / bound_cpu
                ours += f"; CPU {fmt_t(cost_cpu)} × {ev:.0f} = {fmt_t(bound_cpu)}"
                ratios += f", CPU {ratio:.2g}"
            row(f"Compute bound of the same swing, {text}, DOP853: RHS cost × RHS evaluations "
                "(the free knee's RHS, BM_Rhs*)", ours,
                f"scipy DOP853: {f.get('scipy_rhs_evaluations')} evaluations per swing", ratios,
                "swing ≤ 1.3× bound" if path == "coefficients" else "reported",
                ratio <= 1.3 if path == "coefficients" else None)
        cost, bound = f.get(f"rhs_chained_{path}_s"), f.get(f"swing_{path}_latency_bound_s")
        cost_cpu = f.get(f"rhs_chained_{path}_cpu_s")
        bound_cpu = f.get(f"swing_{path}_latency_bound_cpu_s")
        if cost and ev and bound and t:
            ours = f"wall {fmt_t(cost)} × {ev:.0f} = {fmt_t(bound)}"
            ratios = f"swing ÷ bound: wall {t['median'] / bound:.2g}"
            if cost_cpu and bound_cpu:
                ours += f"; CPU {fmt_t(cost_cpu)} × {ev:.0f} = {fmt_t(bound_cpu)}"
                ratios += f", CPU {f[f'swing_{path}_cpu_s']['median'] / bound_cpu:.2g}"
            row(f"The same bound at the RHS's latency, {text}: each evaluation's state waits for the "
                "last one's accelerations, as DOP853's stages do (BM_Rhs*Chained)", ours, "", ratios,
                "reported", None)
    for th in (1, 2):
        k = f"verified_swings_per_s_threads{th}"
        if k in f:
            row(f"Verified swings/s, body path, {th} thread{'s' if th > 1 else ''}: 512 kinematic "
                "twins of Sys H on `problems/sys_h_swing.json`'s free swing (its wall removed, "
                "final state only, as verification compares it)",
                fmt_r(f[k], "/s"), "", "", "≥ 40,000/s on 2 threads" if th == 2 else "",
                f[k]["median"] >= 40000 if th == 2 else None)
    st = res.get("startup")
    if st:
        for name, what in (("simulate", "`limbmatch simulate problems/sys_h_swing.json`"),
                           ("version", "`limbmatch --version`")):
            if name in st:
                c = st[name]["cpu_s"]
                libs = st.get("shared_libraries") or []
                row(f"Start-up: {what} as a process, CPU (user + system, getrusage of the child; "
                    f"{st['runs']} runs, load {st['load_average'][0]:.2f})",
                    f"{fmt_t(c)}; {st.get('relocations')} relocations, {len(libs)} shared objects "
                    f"({', '.join(Path(l).name for l in libs)})", "", "",
                    "≤ 5 ms CPU" if name == "simulate" else "reported",
                    c["median"] <= 5e-3 if name == "simulate" else None)
    if "count_1mm_threads2_s" in f:
        row(f"Exact count, `problems/sys_h_kinematic.json` at a 1 mm grid ({f['count_1mm_tuples']:.3g} tuples, "
            f"{int(f['count_1mm_solutions'])} solutions), 2 threads", fmt_t(f["count_1mm_threads2_s"]),
            ("numpy brute force on the same job at 1 mm (`benchmarks/harness/jobs/sys_h_kinematic_1mm.json`) "
             + fmt_t(f["count_1mm_numpy_s"]) + " (1 run)")
            if "count_1mm_numpy_s" in f else "brute force not run (--quick)",
            (f"{f['count_1mm_numpy_s'] / f['count_1mm_threads2_s']['median']:.3g}× (medians)"
             if "count_1mm_numpy_s" in f else ""), "≤ 0.1 s, = brute force",
            [("time", f["count_1mm_threads2_s"]["median"] <= 0.1)] +
            ([("count", f["count_1mm_solutions"] == f["count_1mm_brute"])]
             if "count_1mm_brute" in f else []))
    for um, _, _ in COUNT_STEPS:
        k = f"count_{um}um"
        if k in f:
            c = f[k]
            job = f"`benchmarks/harness/jobs/sys_h_kinematic_{um // 1000}mm.json`"
            row(f"Exact count, `problems/sys_h_kinematic.json` at a {um / 1000:g} mm grid "
                f"({c['tuples']:.3g} tuples), 1 thread",
                fmt_t(c["threads1_s"]), f"numpy on the same job at {um / 1000:g} mm ({job}) "
                + fmt_t(c["numpy_s"]), fmt_r(c["ratio_threads1"]),
                "ratio vs numpy", None)
            row(f"Exact count, the same at {um / 1000:g} mm, 2 threads", fmt_t(c["threads2_s"]),
                "numpy " + fmt_t(c["numpy_s"]), fmt_r(c["ratio_threads2"]), "", None)
    for g in f.get("grid_method", []):
        row(f"Tolerance grid method on `problems/sys_h_kinematic.json`, {g['name'].split('/', 1)[1].replace('/real_time', '')} "
            f"({g['points']:.3g} points, {int(g['solutions'])} within 1e-3)", fmt_t(g["seconds"]),
            "", "", "≥ 1e9 points in seconds", g["points"] >= 1e9 and g["seconds"]["median"] < 10)
    if "refine_slsqp_s" in f:
        row(f"Refinement, min mass on `problems/sys_h_kinematic.json`'s design space "
            f"({f['refine_mass_kg']['limbmatch']:.6g} kg), NLopt SLSQP, 1 thread",
            f"wall {fmt_t(f['refine_slsqp_s'])}; CPU {fmt_t(f['refine_slsqp_cpu_s'])}",
            f"scipy SLSQP on the same problem (refine_scipy.py) wall {fmt_t(f['refine_scipy_s'])}; CPU {fmt_t(f['refine_scipy_cpu_s'])}",
            f"wall {fmt_r(f['refine_ratio'])}; CPU {fmt_r(f['refine_ratio_cpu'])}", "≤ 30 µs; ≥ 15×",
            [("time", f["refine_slsqp_s"]["median"] <= 30e-6),
             ("ratio", f["refine_ratio"]["median"] >= 15)])
    for key, label in (("refine_micro_BM_RefineMinMassIpopt", "Ipopt (exact Hessian)"),
                       ("refine_micro_BM_RefineMinMassCobyla", "NLopt COBYLA")):
        if key in f:
            row(f"Refinement, same problem, {label}", fmt_t(f[key]), "", "", "reported", None)
    for key, label, target, limit in (
            ("nearest_BM_NearestOneBudget", "one 4 kg budget", "≤ 2 s", 2.0),
            ("nearest_BM_NearestSweep10", "the job's 10-budget sweep", "≤ 20 s", 20.0)):
        if key in f:
            n = f[key]
            row(f"Nearest under a mass budget, `problems/sys_h_nearest_socket.json`, {label} "
                f"({n['evaluations']:.0f} simulated deviations, {n['swings']:.0f} swings)",
                f"wall {fmt_t(n['seconds'])}", "", "", target,
                n["seconds"]["median"] <= limit)
    e2e = res["end_to_end"]
    if e2e.get("available"):
        ph = "; ".join(f"{k} {fmt_t(v)}" for k, v in e2e["phases"].items() if v) or "none reported"
        row("End to end, `limbmatch run problems/sys_h_kinematic.json`", fmt_t(e2e["wall"]),
            "", "", "≤ 100 ms wall", e2e["wall"]["median"] <= 0.1)
        L.append(f"\nEnd-to-end phases (results.json `seconds`, median [min–max] over {rounds_n} runs; "
                 f"the rest of the wall time lies outside the phases that results.json reports): {ph}\n")
    else:
        row("End to end, `limbmatch run` on the Sys H kinematic job", "not available", "", "",
            "≤ 100 ms wall", None)
        L.append(f"\nEnd to end: {e2e.get('reason')}; the harness runs it as soon as it exists.\n")

    pr = res.get("profiles") or {}
    if any(pr.values()):
        L.append("\n## Profiles (perf record, share of the samples)\n")
        L.append("What the swing, verified-swing and start-up figures are made of, measured in "
                 "this run (`perf record -F 5000`; the start-up over 30 processes).\n")
        for key, title in (("swing_coefficients", "Swing of `problems/sys_h_swing.json`, coefficient "
                            "path, DOP853 (BM_SwingSysH/bodies:0/tol_exp:10/stepper:0)"),
                           ("verified_swings_threads2", "Verified swings, body path, 2 threads "
                            "(BM_VerifiedSwings/threads:2)"),
                           ("startup_simulate_dso", "Start-up, `limbmatch simulate "
                            "problems/sys_h_swing.json`, by object"),
                           ("startup_simulate", "The same, by function")):
            rows = pr.get(key)
            if rows:
                L.append(f"- {title}: " + "; ".join(f"{name} {pct:.1f} %" for pct, name in rows))
        L.append("")
    L.append("\n## Scaling\n")
    L.append("| measure | value | target | |")
    L.append("|---|---|---|---|")
    for case, label, expect in (("BM_CountKinematic", "exact count", "sublinear"),
                                ("BM_SearchKinematic", "search (visits every solution)", "≈ 1")):
        for th in (1, 2):
            k = f.get(f"{case}_exponent_threads{th}")
            if k is not None:
                ok = k < 0.9 if expect == "sublinear" else 0.8 <= k <= 1.2
                L.append(f"| time ∝ N^k, {label}, {th} thread(s), k = | {k:.2f} | {expect} | "
                         f"{verdict(ok)} |")
    for key, label in (("BM_CountKinematic_speedup", "exact count"),
                       ("BM_SearchKinematic_speedup", "search"),
                       ("verified_swings_speedup", "verified swings (512)")):
        if key in f:
            s = f[key]
            at = f" at {s['step_um'] / 1000:g} mm" if "step_um" in s else ""
            L.append(f"| speed-up 1 → 2 threads, {label}{at} | {s['median_ratio']:.2f}× "
                     f"(pairs {fmt_r(s['pairs'])}) | ≥ 1.8× | {verdict(s['median_ratio'] >= 1.8)} |")
    for case, label in (("BM_CountKinematic", "exact count"), ("BM_SearchKinematic", "search")):
        by = f.get(f"{case}_speedups_by_size")
        if by:
            L.append(f"| speed-up 1 → 2 threads, {label}, by grid step | " + ", ".join(
                f"{r['step_um'] / 1000:g} mm {r['median_ratio']:.2f}×" for r in by) + " | | |")
    mem = res.get("memory", {})
    for key, label in (("count", "exact count (benchmark process)"), ("search", "`limbmatch search`")):
        rows = [r for r in mem.get(key, []) if r.get("max_rss_kb") and r.get("tuples")]
        if len(rows) >= 2:
            lo, hi = rows[0], rows[-1]
            growth = hi["max_rss_kb"] / lo["max_rss_kb"]
            L.append(f"| peak RSS, {label}: {lo['max_rss_kb'] / 1024:.1f} MiB at {lo['tuples']:.3g} "
                     f"tuples → {hi['max_rss_kb'] / 1024:.1f} MiB at {hi['tuples']:.3g} | "
                     f"×{growth:.2f} | independent of grid size | {verdict(growth < 1.5)} |")
    if plot_files:
        L.append("\nPlots: " + ", ".join(f"[{p.name}](plots/{p.name})" for p in plot_files) + "\n")
        for p in plot_files:
            L.append(f"![{p.stem}](plots/{p.name})")
        L.append("")

    py = res.get("python")
    if py:
        L.append("\n## Python (python_bench.py: Sys H swing, body path)\n")
        L.append("| measure | swings/s | ÷ process per swing | ÷ C++ swing (1 thread) | target | |")
        L.append("|---|---|---|---|---|---|")
        sp, ra = py["swings_per_s"], py["ratios"]
        L.append(f"| C++ swing, simulate_bench BM_SysHSwing/bodies, 1 thread | "
                 f"{fmt_r(sp['cpp'], '/s')} | | | | |")
        L.append(f"| `limbmatch simulate FILE`, a process per swing | {fmt_r(sp['process'], '/s')} "
                 "| | | | |")
        for key, label in (("simulate_loop", "simulate() in a loop"),
                           ("simulate_many_threads1", "simulate_many(), 1 thread"),
                           ("simulate_many_threads2", "simulate_many(), 2 threads"),
                           ("simulate_many_threads2_samples",
                            "simulate_many(), 2 threads, every result's samples as numpy")):
            target, ok = "", None
            if key == "simulate_many_threads2":
                twice = ra["simulate_many_threads2_vs_cpp_threads2"]
                target = (f"≥ 100× process; ≥ ½ C++ on 2 threads (÷ twice the C++ rate: "
                          f"{fmt_r(twice)})")
                ok = [("process", ra[f"{key}_vs_process"]["median"] >= 100),
                      ("C++", twice["median"] >= 0.5)]
            L.append(f"| {label} | {fmt_r(sp[key], '/s')} | {fmt_r(ra[key + '_vs_process'])} | "
                     f"{fmt_r(ra[key + '_vs_cpp'])} | {target} | "
                     f"{'' if ok is None else verdict(ok)} |")
        L.append("")

    L.extend(report_page_md())

    L.append("\n## Answer checks (the comparators do the same work)\n")
    L.append("| check | result | detail |")
    L.append("|---|---|---|")
    for c in res["checks"]:
        L.append(f"| {c['check']} | {'pass' if c['passed'] else '**FAIL**'} | {c['detail']} |")

    L.append("\n## All micro-benchmarks (median [min–max] of the repetitions, wall time)\n")
    L.append("| program | benchmark | time |")
    L.append("|---|---|---|")
    for r in res.get("micro", []):
        L.append(f"| {r['program']} | {r['name']} | {fmt_t(r['seconds'])} |")
    return "\n".join(L) + "\n"


# ---------------------------------------------------------------- main


def render_only(out_dir):
    doc = json.loads((out_dir / "results.json").read_text())
    res = {k: doc[k] for k in ("figures", "checks", "scaling", "memory", "end_to_end", "micro")}
    res["python"] = doc.get("python")
    res["startup"] = doc.get("startup")
    res["profiles"] = doc.get("profiles")
    # JSON turned the thread-count keys into strings
    res["scaling"] = {case: {int(th): rows for th, rows in v.items()}
                      for case, v in (res["scaling"] or {}).items()}
    plot_files = plots(res, out_dir / "plots")
    (out_dir / "results.md").write_text(report_md(doc["machine"], res, doc["rounds"],
                                                  doc["repetitions"], plot_files))
    return 0


def main():
    p = argparse.ArgumentParser(description="limbmatch benchmark harness")
    p.add_argument("--build-dir", default=str(REPO / "build-bench"))
    p.add_argument("--repetitions", type=int, default=5, help="Google Benchmark repetitions")
    p.add_argument("--rounds", type=int, default=5, help="paired limbmatch/comparator rounds")
    p.add_argument("--skip-build", action="store_true")
    p.add_argument("--quick", action="store_true",
                   help="2 repetitions and rounds, no 1 mm numpy brute force (a smoke run)")
    p.add_argument("--out-dir", default=None,
                   help="where results.json/.md and plots/ go (default: benchmarks/, or "
                        "BUILD_DIR/quick-results with --quick, so that a smoke run never "
                        "replaces the committed table)")
    p.add_argument("--render-only", action="store_true",
                   help="rewrite results.md and the plots from the results.json of a complete run")
    args = p.parse_args()
    if args.out_dir is None:
        args.out_dir = str(Path(args.build_dir) / "quick-results") if args.quick else str(BENCH)
    if args.render_only:
        return render_only(Path(args.out_dir))
    if args.quick:
        args.repetitions, args.rounds = 2, 2
    out_dir = Path(args.out_dir)
    raw_dir = Path(args.build_dir) / "benchmark-raw"

    info = machine_info()
    t_start = time.perf_counter()
    present = build(args.build_dir, args.skip_build)
    raw_dir.mkdir(parents=True, exist_ok=True)
    log("targets:", ", ".join(present))

    micro_docs = {}
    for prog in present:
        if prog in NOT_GBENCH:
            continue
        try:
            micro_docs[prog] = gbench(bench_path(args.build_dir, prog), repetitions=args.repetitions,
                                      out=raw_dir / f"{prog}.json")
        except Exception as e:  # one failing program must not lose the others
            log(f"{prog}: {e}")

    rounds = paired_rounds(args.build_dir, args.rounds, present)
    tight_py = python_json([BENCH / "compare" / "swing_scipy.py", "--repeats", "1", "--tol", "1e-13"])
    brute = None
    if not args.quick:
        brute = python_json([BENCH / "compare" / "count_numpy.py", JOBS / "sys_h_kinematic_1mm.json",
                             "--step", "0.001", "--repeats", "1"], timeout=7200)
    memory = memory_scaling(args.build_dir, present)
    e2e = end_to_end(args.build_dir, args.rounds)
    start = startup(args.build_dir)
    log("start-up:", json.dumps(start))
    profs = profiles(args.build_dir, present)
    # The service (limbmatch serve) against the process path: serve_bench.py.
    service = None
    try:
        service = python_json([HERE / "serve_bench.py", "--cli", Path(args.build_dir) / "limbmatch",
                               "--seconds", "1", "--rounds", "1" if args.quick else "5"], timeout=600)
        log("service:", json.dumps(service))
    except Exception as e:  # an older build without `limbmatch serve`
        log(f"service: {e}")
    # Swings per second from Python against the process path: python_bench.py.
    python = None
    if "_limbmatch" in present:
        try:
            python = python_json([HERE / "python_bench.py", "--build-dir", args.build_dir,
                                  "--rounds", str(args.rounds)], timeout=1800)
            log("python:", json.dumps(python["swings_per_s"]))
        except Exception as e:
            log(f"python: {e}")
    info["load_average_end"] = os.getloadavg()
    info["harness_seconds"] = time.perf_counter() - t_start

    res = analyse(micro_docs, rounds, memory, e2e, brute, tight_py)
    res["startup"] = start
    res["profiles"] = profs
    res["micro"] = summarise_micro(micro_docs)
    res["python"] = python
    plot_files = plots(res, out_dir / "plots")
    doc = {"machine": info, "repetitions": args.repetitions, "rounds": args.rounds,
           "targets_built": present, "figures": res["figures"], "checks": res["checks"],
           "scaling": res.get("scaling"), "memory": res["memory"], "end_to_end": res["end_to_end"],
           "micro": res["micro"], "paired_rounds": rounds, "tight_reference": tight_py,
           "brute_force_1mm": brute, "startup": start, "profiles": profs, "service": service, "python": python, "plots": [str(p.relative_to(out_dir)) for p in plot_files]}
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "results.json").write_text(json.dumps(doc, indent=1, default=str) + "\n")
    (out_dir / "results.md").write_text(report_md(info, res, args.rounds, args.repetitions, plot_files))
    failed = [c for c in res["checks"] if not c["passed"]]
    log(f"done in {info['harness_seconds']:.0f} s; {len(res['checks'])} checks, {len(failed)} failed; "
        f"wrote {out_dir / 'results.md'}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
