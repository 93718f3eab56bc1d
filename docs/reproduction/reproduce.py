#!/usr/bin/python3
"""Generates docs/reproduction.md: both source papers, claim by claim, beside
what limbmatch computes.

    /usr/bin/python3 docs/reproduction/reproduce.py \
        --limbmatch build/limbmatch --count build/limbmatch_reproduce_count --out docs

Every number of the document comes from a `limbmatch` command (or the count
helper) run here, or from arithmetic on their output shown in the document.
The template (docs/reproduction/template.md) names each number
`{{FORMAT|name}}`; the output prints it followed by `<!--v:name-->`, and
`{{<BOUND|name}}` prints the bound followed by `<!--lt:name-->` (the value
must stay below it: round-off-sized differences). values.json keeps every
value at full precision. tests/reproduction_test.cpp regenerates with
--fast (skips the two slowest searches) and compares number by number.

Standard library only, except the plots (matplotlib, skipped by --no-plots).
"""
import argparse
import copy
import json
import math
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


class Context:
    def __init__(self, args):
        self.cli = args.limbmatch
        self.count_tool = args.count
        self.out = args.out
        self.fast = args.fast
        self.values = {}
        self.skipped = []
        self.inputs = os.path.join(self.out, "reproduction", "jobs")
        os.makedirs(self.inputs, exist_ok=True)

    def run(self, *argv):
        r = subprocess.run([self.cli, *argv], capture_output=True, text=True, cwd=ROOT, timeout=600)
        if r.returncode != 0:
            sys.exit(f"reproduce: limbmatch {' '.join(argv)} failed ({r.returncode}): {r.stderr}")
        return json.loads(r.stdout)

    def count(self, job):
        r = subprocess.run([self.count_tool, job], capture_output=True, text=True, cwd=ROOT, timeout=600)
        if r.returncode != 0:
            sys.exit(f"reproduce: count {job} failed: {r.stderr}")
        return json.loads(r.stdout)

    def write_input(self, name, doc):
        """Writes a generated job or scenario; returns its path as the document shows it."""
        with open(os.path.join(self.inputs, name), "w") as f:
            json.dump(doc, f, indent=1, sort_keys=True)
            f.write("\n")
        return "docs/reproduction/jobs/" + name

    def abs(self, shown):
        """A path as the document shows it ('docs/reproduction/jobs/x') -> where it was written."""
        if shown.startswith("docs/reproduction/jobs/"):
            return os.path.join(self.inputs, shown[len("docs/reproduction/jobs/"):])
        return os.path.join(ROOT, shown)

    def set(self, name, value):
        self.values[name] = float(value)


def load(path):
    with open(os.path.join(ROOT, path)) as f:
        return json.load(f)


# ---------------------------------------------------------------- helpers

def crossings(t, x):
    """Times where x changes sign (linear interpolation between samples)."""
    out = []
    for i in range(len(x) - 1):
        if x[i] == 0.0:
            out.append(t[i])
        elif x[i] * x[i + 1] < 0:
            out.append(t[i] - x[i] * (t[i + 1] - t[i]) / (x[i + 1] - x[i]))
    return out


def half_period_stats(t, x):
    zc = crossings(t, x)
    gaps = [b - a for a, b in zip(zc, zc[1:])]
    return (zc[-1] - zc[0]) / (len(zc) - 1), min(gaps), max(gaps), len(zc)


def limb_from_design(v, pos):
    return {"thigh": {"length": 0.6, "masses": [{"mass": v["m1a"], "position": pos["m1a"]},
                                                {"mass": v["m1b"], "position": pos["m1b"]}]},
            "shank": {"length": 0.5, "masses": [{"mass": v["m2a"], "position": pos["m2a"]},
                                                {"mass": v["m2b"], "position": pos["m2b"]}]}}


def point_mass_coefficients(m1a, l1a, m1b, l1b, l1, m2a, l2a, m2b, l2b, l2):
    """Paper 2's eqs. (3)-(7), (17), (25), (26) as printed (offsets l1b, l2b)."""
    p1b, p2b = l1a + l1b, l2a + l2b
    d = m2a * l2a + m2b * p2b
    return {"a": m2a * l2a ** 2 + m2b * p2b ** 2, "b": d * l1, "d": d,
            "e": m1a * l1a + m1b * p1b + (m2a + m2b) * l1,
            "f": m1a * l1a ** 2 + m1b * p1b ** 2 + (m2a + m2b) * l1 ** 2,
            "h": l1 + l2, "k": m1a + m1b + m2a + m2b, "s": m2a + m2b}


# ---------------------------------------------------------------- paper 1

def paper1(cx):
    c = cx.run("coeffs", "problems/dantchev_table1.json")
    g = 9.8
    a, b, d, e, f = c["a"], c["b"], c["d"], c["e"], c["f"]
    m2, C2, L1 = c["s"], c["d"] / c["s"], c["b"] / c["d"]
    I1, I2 = f - m2 * L1 ** 2, a
    m1C1 = e - m2 * L1
    # Delta0 = I1 I2 + m2 L1^2 I2 - m2^2 L1^2 C2^2 cos^2 = a f - b^2 cos^2
    cx.set("p1.delta0_const", a * f)
    cx.set("p1.delta0_cos2", b * b)
    cx.set("p1.c_ratio", a * f / (b * b))
    # eq. (35): each a_i of eq. (31) divided through by -b^2
    cx.set("p1.a1_sin1", g * a * e / b ** 2)
    cx.set("p1.a1_sin2", g * m2 ** 2 * C2 ** 2 * L1 / b ** 2)
    cx.set("p1.a3", m2 * C2 * I2 * L1 / b ** 2)
    cx.set("p1.a4_1", g * C2 * m2 * L1 * m1C1 / b ** 2)
    cx.set("p1.a4_2", g * C2 * m2 * L1 * L1 * m2 / b ** 2)
    cx.set("p1.a4_3", g * C2 * m2 * I1 / b ** 2)
    cx.set("p1.a5", m2 * C2 * L1 * (L1 ** 2 * m2 + I1) / b ** 2)

    # eqs. (30)-(31) against limbmatch's accelerations on Fig. 4's samples
    fig4 = cx.run("simulate", "problems/dantchev_fig4_swing.json")
    worst = 0.0
    for s in fig4["samples"]:
        t1, t2, w1, w2 = s["hip"], s["shank"], s["hip_rate"], s["shank_rate"]
        x = t1 - t2
        D = I1 * I2 + m2 * L1 ** 2 * (I2 - m2 * C2 ** 2 * math.cos(x) ** 2)
        a1 = g / D * (m2 ** 2 * C2 ** 2 * L1 * math.cos(x) * math.sin(t2) - I2 * e * math.sin(t1))
        a2 = m2 ** 2 * C2 ** 2 * L1 ** 2 * math.cos(x) * math.sin(x) / D
        a3 = m2 * C2 * I2 * L1 * math.sin(x) / D
        a4 = -g * C2 * m2 / D * (L1 * (m1C1 * math.sin(t1) * math.cos(x)
                                       + L1 * m2 * math.cos(t1) * math.sin(x)) - I1 * math.sin(t2))
        a5 = m2 * C2 * L1 * math.sin(x) * (L1 ** 2 * m2 + I1) / D
        a6 = a2
        acc1 = a1 - a2 * w1 ** 2 - a3 * w2 ** 2
        acc2 = -a4 + a5 * w1 ** 2 + a6 * w2 ** 2
        scale = max(abs(s["hip_acc"]), abs(s["shank_acc"]), 1.0)
        worst = max(worst, abs(acc1 - s["hip_acc"]) / scale, abs(acc2 - s["shank_acc"]) / scale)
    cx.set("p1.eq30_vs_limbmatch", worst)

    # small oscillations: limbmatch modes vs the closed form (39)-(40)
    modes = cx.run("modes", "problems/dantchev_table1.json", "--gravity", "9.8")
    m1, m2m = modes["modes"]
    cx.set("p1.omega1", m1["omega"]); cx.set("p1.T1", m1["period"]); cx.set("p1.r1", m1["shape"]["shank"])
    cx.set("p1.half1", m1["period"] / 2)
    cx.set("p1.omega2", m2m["omega"]); cx.set("p1.T2", m2m["period"]); cx.set("p1.r2", m2m["shape"]["shank"])
    cx.set("p1.half2", m2m["period"] / 2)
    cx.set("p1.omega_locked", modes["locked"]["omega"]); cx.set("p1.T_locked", modes["locked"]["period"])
    cx.set("p1.half_locked", modes["locked"]["period"] / 2)
    w39 = math.sqrt(g) * math.sqrt(m1C1 + L1 * m2) / math.sqrt(L1 * m2 * (C2 + L1) + I1)
    cx.set("p1.omega39", w39)
    cx.set("p1.omega_inphase", math.sqrt(g * e / (f + b)))
    cx.set("p1.T39", 2 * math.pi / w39); cx.set("p1.half39", math.pi / w39)
    r40a = (m1C1 + L1 * m2) * (C2 * L1 * m2 + I2) / (C2 * m2 * (L1 * m2 * (C2 + L1) + I1))
    r40b = (w39 ** 2 * C2 * L1 * m2 + I2) / (g * C2 * m2)
    cx.set("p1.r40a", r40a); cx.set("p1.r40b", r40b)
    # residual of the paper's (omega, r) in the eigenproblem K v = omega^2 M0 v (rows 1, 2), N m / rad
    cx.set("p1.res39_row1", g * e - w39 ** 2 * (f + b * r40a))
    cx.set("p1.res39_row2", g * d * r40a - w39 ** 2 * (b + a * r40a))
    # the correct eigen-pairs satisfy it: row residual of limbmatch's slow mode
    w = m1["omega"]; r = m1["shape"]["shank"]
    cx.set("p1.res_modes", max(abs(g * e - w * w * (f + b * r)), abs(g * d * r - w * w * (b + a * r))))

    # nonlinear small-amplitude simulations started on each mode shape
    base = load("problems/dantchev_fig3_swing.json")
    for k, mode in (("1", m1), ("2", m2m)):
        amp = 0.01
        sc = copy.deepcopy(base)
        sc["description"] = f"Paper 1's leg started on normal mode {k} (theta1 = {amp} rad, phi = r theta1), at rest: its period, measured."
        rk = mode["shape"]["shank"]
        sc["scenario"]["initial"] = {"hip": amp, "knee": amp - amp * rk, "hip_rate": 0.0, "knee_rate": 0.0}
        sc["scenario"]["sample_interval"] = 0.001
        shown = cx.write_input(f"p1_mode{k}_small.json", sc)
        sim = cx.run("simulate", cx.abs(shown))
        t = [s["t"] for s in sim["samples"]]
        x = [s["hip"] for s in sim["samples"]]
        mean_half, _, _, n = half_period_stats(t, x)
        cx.set(f"p1.sim_T{k}", 2 * mean_half)

    # Fig. 3 and Fig. 4
    series = {}
    for fig, path in (("fig3", "problems/dantchev_fig3_swing.json"), ("fig4", "problems/dantchev_fig4_swing.json")):
        sim = fig4 if fig == "fig4" else cx.run("simulate", path)
        S = sim["samples"]
        t = [s["t"] for s in S]
        series[fig] = S
        for key, name in (("hip", "th1"), ("shank", "th2")):
            x = [s[key] for s in S]
            cx.set(f"p1.{fig}.{name}_min", min(x)); cx.set(f"p1.{fig}.{name}_max", max(x))
            mean_half, lo, hi, n = half_period_stats(t, x)
            cx.set(f"p1.{fig}.{name}_half", mean_half)
            cx.set(f"p1.{fig}.{name}_half_min", lo); cx.set(f"p1.{fig}.{name}_half_max", hi)
        E = [s["energy"] for s in S]
        cx.set(f"p1.{fig}.energy", E[0])
        cx.set(f"p1.{fig}.energy_drift", max(abs(v - E[0]) for v in E))
        cx.set(f"p1.{fig}.events", len(sim["events"]))
        # amplitude the step-length formula uses: the largest hip angle reached
        th = max(abs(s["hip"]) for s in S)
        cx.set(f"p1.{fig}.amp_deg", math.degrees(th))
        cx.set(f"p1.{fig}.step_chord", 2 * (c["h"]) * math.sin(th))
    h = c["h"]
    cx.set("p1.h", h)
    # Section 7's arithmetic, redone
    cx.set("p1.step_18", h * math.sin(math.radians(18)))
    cx.set("p1.step_50", h * math.sin(math.radians(50)))
    cx.set("p1.step_2L_9", 2 * h * math.sin(math.radians(9)))
    cx.set("p1.step_2L_25", 2 * h * math.sin(math.radians(25)))
    cx.set("p1.v_081_06", 0.6 / 0.81 * 3.6)
    cx.set("p1.v_081_027", 0.27 / 0.81 * 3.6)
    cx.set("p1.v_044_06", 0.6 / 0.44 * 3.6)
    cx.set("p1.v_044_068", 0.68 / 0.44 * 3.6)
    cx.set("p1.step_for_59", 5.9 / 3.6 * 0.44)
    cx.set("p1.steps_per_h_067", 3600 / 0.67)
    cx.set("p1.v_067_06", 0.6 / 0.67 * 3.6)
    cx.set("p1.v_model_06", 0.6 / (m1["period"] / 2) * 3.6)
    cx.set("p1.slow_half", 0.3 / 0.5)
    cx.set("p1.fast_half", 0.7 / 2.0)
    return series


# ---------------------------------------------------------------- paper 2

SYS_H = dict(m1a=4.0, l1a=0.2, m1b=3.5, l1b=0.2, l1=0.6, m2a=2.0, l2a=0.1, m2b=1.5, l2b=0.2, l2=0.5)


def interpretation_jobs():
    """(key, description, transform(job), slow_kinematic) for paper 2's Section 4 grid."""
    def free(j):
        return [j["design"]["thigh"]["free"][0], j["design"]["thigh"]["free"][1],
                j["design"]["shank"]["free"][0], j["design"]["shank"]["free"][1]]

    def pos_key(v):
        return "position" if "position" in v else "offset"

    def nonzero(step):
        def f(j):
            for v in free(j):
                v[pos_key(v)][0] = step
                v["mass"][0] = 1e-6
        return f

    def strict(j):
        step = j["search"].get("position_step", 0.05)
        for v in free(j):
            v[pos_key(v)][1] = round(v[pos_key(v)][1] - step, 10)
            v["mass"][1] -= 1e-6

    def both(j):
        nonzero(0.05)(j); strict(j)

    def absolute(j):
        fr = free(j)
        for v, lim in ((fr[1], 0.6), (fr[3], 0.5)):
            del v["offset"]
            v["position"] = [0, lim]

    def step(s, nz=False):
        def f(j):
            j["search"]["position_step"] = s
            if nz:
                nonzero(s)(j)
        return f

    def mass_grid(ms, tol):
        def f(j):
            j["search"].update({"method": "grid", "mass_step": ms, "tolerance": tol})
        return f

    return [
        ("shipped", "limbmatch's shipped jobs: offsets, every bound closed, 0.05 m", lambda j: None, False),
        ("nonzero", "no position or offset 0 (no mass at a joint or on another), every mass > 0", nonzero(0.05), False),
        ("strict", "strict upper bounds: every variable < 2x its Sys H value", strict, False),
        ("open", "both: every variable strictly inside (0, 2x)", both, False),
        ("absolute", "l1b, l2b as absolute positions in [0, l1], [0, l2] instead of offsets", absolute, False),
        ("step002", "0.02 m position step (101871 position tuples: the paper's ~10^5?)", step(0.02), True),
        ("step0025nz", "0.025 m position step, no zero position or mass", step(0.025, True), True),
        ("mass025", "masses gridded too (0.25 kg), positions 0.05 m, match within 1% (tolerance grid)", mass_grid(0.25, 1e-2), False),
        ("mass01a", "masses gridded too (0.1 kg), positions 0.05 m, match within 1%", mass_grid(0.1, 1e-2), False),
        ("mass01b", "masses gridded too (0.1 kg), positions 0.05 m, match within 0.1%", mass_grid(0.1, 1e-3), False),
    ]


def paper2(cx):
    c = cx.run("coeffs", "problems/sys_h.json")
    for k in "abdefhks":
        cx.set(f"p2.sysh.{k}", c[k])
    m_total = c["k"]
    ratio_h = (c["k"] - c["s"]) / c["s"]
    cx.set("p2.sysh.ratio", ratio_h)

    # Section 4, limbmatch's shipped jobs (with refinement)
    kin = cx.run("search", "problems/sys_h_kinematic.json", "--threads", "2")
    full = cx.run("search", "problems/sys_h_full.json", "--threads", "2")
    best = {b["objective"]: b for b in kin["best"]}
    cx.set("p2.kin.min_mass", best["min_mass"]["design"]["total_mass"])
    cx.set("p2.kin.min_mass_pct", 100 * (1 - best["min_mass"]["design"]["total_mass"] / m_total))
    cx.set("p2.kin.max_mass", best["max_mass"]["design"]["total_mass"])
    cx.set("p2.kin.min_ratio", best["min_ratio"]["design"]["mass_ratio"])
    cx.set("p2.kin.min_ratio_pct", 100 * (1 - best["min_ratio"]["design"]["mass_ratio"] / ratio_h))
    cx.set("p2.kin.max_ratio", best["max_ratio"]["design"]["mass_ratio"])
    refined = {}
    for r in kin["refine"]:
        ok = [s for s in r["solves"] if s["status"] == "converged"]
        refined[r["objective"]] = min(s["objective"] for s in ok)
        worst = max(s["max_residual"] for s in ok)
        cx.set(f"p2.ref.{r['objective']}.residual", worst)
    cx.set("p2.ref.min_mass", refined["min_mass"])
    cx.set("p2.ref.min_mass_pct", 100 * (1 - refined["min_mass"] / m_total))
    cx.set("p2.ref.max_mass", -refined["max_mass"])
    cx.set("p2.ref.min_ratio", refined["min_ratio"])
    cx.set("p2.ref.min_ratio_pct", 100 * (1 - refined["min_ratio"] / ratio_h))
    cx.set("p2.ref.max_ratio", -refined["max_ratio"])
    fbest = {b["objective"]: b for b in full["best"]}
    cx.set("p2.full.mass", fbest["min_mass"]["design"]["total_mass"])
    cx.set("p2.full.ratio", fbest["min_mass"]["design"]["mass_ratio"])

    # similar level with a residual limb and socket
    sim = cx.run("search", "problems/sys_h_similar_socket.json", "--threads", "2")
    sb = {b["objective"]: b for b in sim["best"]}
    cx.set("p2.sim.solutions", sim["solutions"])
    cx.set("p2.sim.grid_min_mass", sb["min_mass"]["design"]["total_mass"])
    cx.set("p2.sim.grid_lambda", sb["min_mass"]["design"]["lambda"])
    for r in sim["refine"]:
        if r["objective"] == "min_mass":
            ok = [s for s in r["solves"] if s["status"] == "converged"]
            bestsolve = min(ok, key=lambda s: s["objective"])
            cx.set("p2.sim.min_mass", bestsolve["objective"])
            cx.set("p2.sim.lambda", bestsolve["lambda"])
    cx.set("p2.sim.pct", 100 * (1 - cx.values["p2.sim.min_mass"] / m_total))

    # interpretations of the paper's grid
    for key, _, transform, slow in interpretation_jobs():
        for level, src in (("kinematic", "problems/sys_h_kinematic.json"), ("full", "problems/sys_h_full.json")):
            if key == "shipped":
                shown = src
            else:
                j = load(src)
                transform(j)
                j["description"] = f"Paper 2 Section 4 grid interpretation '{key}' ({level})."
                j["refine"] = {"enabled": False}
                j["objectives"] = ["min_mass"]
                j["search"]["sample"] = 100000 if level == "full" else 1
                shown = cx.write_input(f"p2_{key}_{level}.json", j)
            name = f"p2.int.{key}.{level}"
            if slow and level == "kinematic" and cx.fast:
                cx.skipped += [name + ".solutions", name + ".points"]
                continue
            out = kin if shown == src and level == "kinematic" else (full if shown == src else
                                                                     cx.run("search", cx.abs(shown), "--threads", "2", "--force"))
            if shown == src and level == "full":
                # the shipped run's sample holds 10: rerun with every solution in the sample
                j = load(src); j["search"]["sample"] = 100000; j["refine"] = {"enabled": False}
                j["description"] = "limbmatch's shipped full job with every solution in the sample (l2b values)."
                out = cx.run("search", cx.abs(cx.write_input("p2_shipped_full_all.json", j)), "--threads", "2")
                cx.full_all = out
            cx.set(name + ".solutions", out["solutions"])
            cx.set(name + ".points", out["points"])
            if level == "full":
                vals = sorted({round(s["variables"]["l2b"], 9) for s in out["sample"]})
                cx.set(name + ".l2b_values", len(vals))

    # the 1 mm grid, counted without enumeration
    for level, src in (("kinematic", "problems/sys_h_kinematic.json"), ("full", "problems/sys_h_full.json")):
        j = load(src)
        j["search"]["position_step"] = 0.001
        j["description"] = f"limbmatch's Sys H {level} job on a 1 mm position grid (counted by limbmatch_reproduce_count)."
        shown = cx.write_input(f"p2_{level}_1mm.json", j)
        r = cx.count(cx.abs(shown))
        cx.set(f"p2.mm.{level}.solutions", r["solutions"])
        cx.set(f"p2.mm.{level}.points", r["points"])

    # Table 2 samples, by the paper's own formulas (3)-(7), (25), (26)
    kin_s = dict(m1a=3.56, l1a=3.50, m1b=0.30, l1b=0.10, l1=0.6, m2a=1.78, l2a=1.28, m2b=0.15, l2b=0.15, l2=0.5)
    full_s = dict(m1a=6.50, l1a=1.00, m1b=0.25, l1b=0.29, l1=0.6, m2a=3.00, l2a=0.50, m2b=0.15, l2b=0.28, l2=0.5)
    ref = point_mass_coefficients(**SYS_H)
    samples = {"kin": kin_s, "full": full_s,
               "kin10": dict(kin_s, l1a=0.350, l2a=0.128), "full10": dict(full_s, l1a=0.100, l2a=0.050)}
    for name, p in samples.items():
        co = point_mass_coefficients(**p)
        for k in "abdefhks":
            cx.set(f"p2.t2.{name}.{k}", co[k])
            cx.set(f"p2.t2.{name}.{k}_rel", co[k] / ref[k] - 1)
    return kin, full


def equivalence_sims(cx, kin, full):
    """Sys H, a kinematic-only and a fully equivalent design through every event type."""
    kd = [b for b in kin["best"] if b["objective"] == "min_mass"][0]["design"]
    # every full solution has Sys H's mass and mass ratio, so the objectives tie (and
    # `closest` is Sys H itself): take the solution farthest from Sys H
    sysh = [SYS_H[k] for k in ("m1a", "l1a", "m1b", "l1b", "m2a", "l2a", "m2b", "l2b")]
    fd = max(cx.full_all["sample"], key=lambda s: (max(abs(s["variables"][k] - v) for k, v in zip(
        ("m1a", "l1a", "m1b", "l1b", "m2a", "l2a", "m2b", "l2b"), sysh)), -s["index"]))
    for tag, d in (("kin", kd), ("full", fd)):
        for k in ("m1a", "l1a", "m1b", "l1b", "m2a", "l2a", "m2b", "l2b"):
            cx.set(f"p2.design.{tag}.{k}", d["variables"][k])
        cx.set(f"p2.design.{tag}.mass", d["total_mass"])
    limbs = {"sysh": load("problems/sys_h.json"),
             "kin": limb_from_design(kd["variables"], kd["positions"]),
             "full": limb_from_design(fd["variables"], fd["positions"])}
    limbs["sysh"].pop("description", None)
    base = load("problems/sys_h_swing.json")["scenario"]
    scen = {
        "lock": dict(base, surfaces=[]),
        "inelastic": dict(base, surfaces=[{"kind": "wall", "x": 0.3, "restitution": 0.0, "knee": "rigid"}]),
        "elastic": dict(base, surfaces=[{"kind": "wall", "x": 0.3, "restitution": 1.0, "knee": "rigid"}]),
        "trip": dict(base, surfaces=[{"kind": "wall", "x": 0.3, "restitution": 0.0, "knee": "impulse"}]),
    }
    traces = {}
    for sk, sc in scen.items():
        runs = {}
        for lk, limb in limbs.items():
            shown = cx.write_input(f"p2_sim_{sk}_{lk}.json", {"limb": limb, "scenario": sc})
            runs[lk] = cx.run("simulate", cx.abs(shown))
        traces[sk] = runs
        ref = runs["sysh"]
        cx.set(f"p2.sim.{sk}.events", len(ref["events"]))
        kinds = [e["kind"] for e in ref["events"]]
        cx.set(f"p2.sim.{sk}.contacts", kinds.count("contact"))
        cx.set(f"p2.sim.{sk}.unlocks", kinds.count("knee_unlock"))
        peak_h = max(math.hypot(*s["hip_force"]) for s in ref["samples"])
        peak_k = max(math.hypot(*s["knee_force"]) for s in ref["samples"])
        cx.set(f"p2.sim.{sk}.peak_hip", peak_h)
        cx.set(f"p2.sim.{sk}.peak_knee", peak_k)
        for lk in ("kin", "full"):
            r = runs[lk]
            same_events = [e["kind"] for e in r["events"]] == kinds and r["status"] == ref["status"]
            cx.set(f"p2.sim.{sk}.{lk}.same_events", 1 if same_events else 0)
            dt = max([abs(a["t"] - b["t"]) for a, b in zip(r["events"], ref["events"])] or [0.0])
            cx.set(f"p2.sim.{sk}.{lk}.event_dt", dt)
            n = min(len(r["samples"]), len(ref["samples"]))
            dang = max(max(abs(r["samples"][i]["hip"] - ref["samples"][i]["hip"]),
                           abs(r["samples"][i]["knee"] - ref["samples"][i]["knee"])) for i in range(n))
            cx.set(f"p2.sim.{sk}.{lk}.angle", dang)
            dfh = max(math.dist(r["samples"][i]["hip_force"], ref["samples"][i]["hip_force"]) for i in range(n))
            dfk = max(math.dist(r["samples"][i]["knee_force"], ref["samples"][i]["knee_force"]) for i in range(n))
            cx.set(f"p2.sim.{sk}.{lk}.hip_force", dfh)
            cx.set(f"p2.sim.{sk}.{lk}.knee_force", dfk)
    return traces


# ---------------------------------------------------------------- plots

def plots(out, series, traces):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    for fig, S in series.items():
        t = [s["t"] for s in S]
        f, ax = plt.subplots(1, 3, figsize=(15, 4))
        ax[0].plot(t, [s["hip"] for s in S], label="θ1 (thigh)")
        ax[0].plot(t, [s["shank"] for s in S], label="θ2 = φ (shank, absolute)")
        ax[0].set_xlabel("t [s]"); ax[0].set_ylabel("angle [rad]"); ax[0].legend(); ax[0].grid(alpha=.3)
        ax[1].plot([s["hip"] for s in S], [s["hip_rate"] for s in S], lw=.6)
        ax[1].set_xlabel("θ1 [rad]"); ax[1].set_ylabel("θ1' [rad/s]"); ax[1].set_title("phase portrait, thigh"); ax[1].grid(alpha=.3)
        ax[2].plot([s["shank"] for s in S], [s["shank_rate"] for s in S], lw=.6, color="C1")
        ax[2].set_xlabel("θ2 [rad]"); ax[2].set_ylabel("θ2' [rad/s]"); ax[2].set_title("phase portrait, shank"); ax[2].grid(alpha=.3)
        f.suptitle(f"Paper 1, {'Fig. 3' if fig == 'fig3' else 'Fig. 4'}: limbmatch simulate problems/dantchev_{fig}_swing.json")
        f.tight_layout(); f.savefig(os.path.join(out, f"reproduction_p1_{fig}.png"), dpi=90); plt.close(f)

    for sk in ("inelastic", "trip"):
        runs = traces[sk]
        f, ax = plt.subplots(2, 2, figsize=(13, 8))
        styles = {"sysh": ("Sys H", "-", 2.5), "kin": ("kinematic only", "--", 1.5), "full": ("full", ":", 1.5)}
        for lk, (lab, ls, lw) in styles.items():
            S = runs[lk]["samples"]
            t = [s["t"] for s in S]
            ax[0, 0].plot(t, [s["hip"] for s in S], ls=ls, lw=lw, color="C0", label=f"hip θ1, {lab}")
            ax[0, 0].plot(t, [s["knee"] for s in S], ls=ls, lw=lw, color="C1", label=f"knee κ, {lab}")
            ax[0, 1].plot(t, [s["hip_acc"] for s in S], ls=ls, lw=lw, color="C0", label=f"θ1'', {lab}")
            ax[0, 1].plot(t, [s["knee_acc"] for s in S], ls=ls, lw=lw, color="C1", label=f"κ'', {lab}")
            for i, col in ((0, "C2"), (1, "C3")):
                ax[1, 0].plot(t, [s["hip_force"][i] for s in S], ls=ls, lw=lw, color=col, label=f"{'xy'[i]}, {lab}")
                ax[1, 1].plot(t, [s["knee_force"][i] for s in S], ls=ls, lw=lw, color=col, label=f"{'xy'[i]}, {lab}")
        for a, title, yl in ((ax[0, 0], "(a) angles", "rad"), (ax[0, 1], "(b) angular accelerations", "rad/s²"),
                             (ax[1, 0], "(c) hip force on the thigh", "N"), (ax[1, 1], "(d) knee force on the shank", "N")):
            a.set_title(title); a.set_xlabel("t [s]"); a.set_ylabel(yl); a.grid(alpha=.3); a.legend(fontsize=7)
        f.suptitle(f"Paper 2, Fig. 10: Sys H, a kinematic-only and a fully equivalent design ({sk} wall at 0.3 m)")
        f.tight_layout(); f.savefig(os.path.join(out, f"reproduction_p2_fig10_{sk}.png"), dpi=90); plt.close(f)


# ---------------------------------------------------------------- document

PLACEHOLDER = re.compile(r"\{\{([^|{}]+)\|([A-Za-z0-9_.]+)\}\}")


def render(template, values, skipped):
    def sub(m):
        fmt, name = m.group(1), m.group(2)
        if name in skipped:
            return f"(skipped)<!--skip:{name}-->"
        if name not in values:
            sys.exit(f"reproduce: template names an unknown value {name}")
        v = values[name]
        if fmt.startswith("<"):
            bound = float(fmt[1:])
            if not v < bound:
                sys.exit(f"reproduce: {name} = {v} is not below its stated bound {fmt[1:]}")
            return f"{fmt[1:]}<!--lt:{name}-->"
        if fmt == "d":
            return f"{int(round(v))}<!--v:{name}-->"
        return f"{v:{fmt}}<!--v:{name}-->"
    doc = PLACEHOLDER.sub(sub, template)
    if "{{" in doc:
        sys.exit("reproduce: a placeholder was left unfilled: " + doc[doc.index("{{"):][:60])
    return doc


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--limbmatch", required=True)
    ap.add_argument("--count", required=True, help="limbmatch_reproduce_count")
    ap.add_argument("--out", required=True, help="writes OUT/reproduction.md, OUT/reproduction/{values.json,jobs/}, plots")
    ap.add_argument("--fast", action="store_true", help="skip the two slowest searches (for the test)")
    ap.add_argument("--no-plots", action="store_true")
    args = ap.parse_args()
    args.limbmatch = os.path.abspath(args.limbmatch)
    args.count = os.path.abspath(args.count)
    args.out = os.path.abspath(args.out)
    cx = Context(args)
    series = paper1(cx)
    kin, full = paper2(cx)
    traces = equivalence_sims(cx, kin, full)
    with open(os.path.join(HERE, "template.md")) as f:
        doc = render(f.read(), cx.values, set(cx.skipped))
    with open(os.path.join(args.out, "reproduction.md"), "w") as f:
        f.write(doc)
    with open(os.path.join(args.out, "reproduction", "values.json"), "w") as f:
        json.dump({"values": cx.values, "skipped": cx.skipped}, f, indent=1, sort_keys=True)
        f.write("\n")
    if not args.no_plots:
        plots(args.out, series, traces)


if __name__ == "__main__":
    main()
