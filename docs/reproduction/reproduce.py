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

    def precompute(self, names):
        """--fast: takes slow values from the committed values.json (a full run wrote them)."""
        with open(os.path.join(HERE, "values.json")) as f:
            committed = json.load(f)["values"]
        for n in names:
            self.set(n, committed[n])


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
        # other readings of "T1/2": the knee (relative) angle's zero crossings, the spacing of θ1's extrema
        cx.set(f"p1.{fig}.knee_half", half_period_stats(t, [s["knee"] for s in S])[0])
        cx.set(f"p1.{fig}.th1_extrema_half", half_period_stats(t, [s["hip_rate"] for s in S])[0])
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


# ---------------------------------------------------------------- paper 1, Table 1's own data

# Table 1 (kg, m, kg m^2) and Section 4's frustum dimensions.
P1_TABLE = {"thigh": dict(L=0.51, m=11.0, c=0.211, I=0.632142, Ixx=0.1564, Izz=0.03077),
            "shank": dict(L=0.372, m=3.3, c=0.166, I=0.11243, Ixx=0.02319, Izz=0.0034)}
P1_FRUSTUM = {"thigh": dict(R1=0.095, R2=0.055, rho=1062.0), "shank": dict(R1=0.055, R2=0.040, rho=1088.0)}


def p1_cone_limb(model):
    return {link: {"length": P1_TABLE[link]["L"],
                   "cones": [{"length": P1_TABLE[link]["L"], "radius_proximal": P1_FRUSTUM[link]["R1"],
                              "radius_distal": P1_FRUSTUM[link]["R2"], "density": P1_FRUSTUM[link]["rho"],
                              "inertia": model}]}
            for link in ("thigh", "shank")}


def link_properties(c, l1):
    """Each link's mass, centre and inertia about its proximal joint from `limbmatch coeffs`."""
    m2 = c["s"]; m1 = c["k"] - m2
    return {"thigh": dict(m=m1, c=(c["e"] - m2 * l1) / m1, I=c["f"] - m2 * l1 ** 2),
            "shank": dict(m=m2, c=c["d"] / m2, I=c["a"])}


def max_angle_difference(a, b):
    n = min(len(a["samples"]), len(b["samples"]))
    return max(max(abs(a["samples"][i]["hip"] - b["samples"][i]["hip"]),
                   abs(a["samples"][i]["shank"] - b["samples"][i]["shank"])) for i in range(n))


def paper1_data(cx, series):
    """Table 1 against the frustum it says it models, and eqs. (32), (33) against each other;
    series: paper1's Fig. 3 and Fig. 4 samples of Table 1's leg."""
    props = {}
    for model in ("slender", "solid"):
        shown = cx.write_input(f"p1_cones_{model}.json", dict(
            {"description": f"Paper 1's thigh and shank as the frustums of its Section 4 (radii, densities), inertia '{model}'."},
            **p1_cone_limb(model)))
        c = cx.run("coeffs", cx.abs(shown))
        props[model] = link_properties(c, P1_TABLE["thigh"]["L"])
        for k in "adefks":
            cx.set(f"p1.cone.{model}.{k}", c[k])
    for link in ("thigh", "shank"):
        t, fr, sl, so = P1_TABLE[link], P1_FRUSTUM[link], props["slender"][link], props["solid"][link]
        R1, R2, rho, L = fr["R1"], fr["R2"], fr["rho"], t["L"]
        cx.set(f"p1.data.{link}.cone_mass", sl["m"])
        cx.set(f"p1.data.{link}.mass_ratio", t["m"] / sl["m"])
        cx.set(f"p1.data.{link}.cone_com_cm", 100 * sl["c"])
        cx.set(f"p1.data.{link}.eq33", 1e4 * sl["I"])           # kg cm^2
        cx.set(f"p1.data.{link}.solid", 1e4 * so["I"])
        cx.set(f"p1.data.{link}.eq33_table_mass", 1e4 * sl["I"] * t["m"] / sl["m"])
        # eq. (32) from the table's own Ixx, Izz, m, c; and the rigid-body transverse inertia Ixx + m c^2
        cx.set(f"p1.data.{link}.eq32", 1e4 * ((2 * t["Ixx"] - t["Izz"]) / 2 + t["m"] * t["c"] ** 2))
        cx.set(f"p1.data.{link}.steiner", 1e4 * (t["Ixx"] + t["m"] * t["c"] ** 2))
        # the frustum's own principal inertias about its centre (kg cm^2)
        izz = rho * math.pi / 2 * L / 5 * sum(R1 ** i * R2 ** (4 - i) for i in range(5))
        cx.set(f"p1.data.{link}.cone_izz", 1e4 * izz)
        cx.set(f"p1.data.{link}.cone_ixx", 1e4 * (so["I"] - so["m"] * so["c"] ** 2))
        cx.set(f"p1.data.{link}.solid_rel", so["I"] / sl["I"] - 1)
    # eq. (35)'s denominator a f / b^2 with both inertias from eq. (32), and both from eq. (33)
    th, sh = P1_TABLE["thigh"], P1_TABLE["shank"]
    b2 = (sh["m"] * sh["c"] * th["L"]) ** 2
    for eq in ("eq32", "eq33"):
        I1, I2 = cx.values[f"p1.data.thigh.{eq}"] / 1e4, cx.values[f"p1.data.shank.{eq}"] / 1e4
        cx.set(f"p1.data.c_ratio_{eq}", I2 * (I1 + sh["m"] * th["L"] ** 2) / b2)
    for k in "af":
        cx.set(f"p1.cone.{k}_rel", cx.values[f"p1.cone.solid.{k}"] / cx.values[f"p1.cone.slender.{k}"] - 1)
    # the swing of each frustum leg, and of Table 1's leg with the rigid-body inertia Ixx + m c^2
    steiner = {link: {"length": P1_TABLE[link]["L"], "segments": [
        {"mass": P1_TABLE[link]["m"], "com": P1_TABLE[link]["c"], "inertia_com": P1_TABLE[link]["Ixx"]}]}
        for link in ("thigh", "shank")}
    c = cx.run("coeffs", cx.abs(cx.write_input("p1_table1_steiner.json", dict(
        {"description": "Paper 1's Table 1 leg with each inertia the rigid-body Ixx + m c^2 (eq. 32 with Ixx for (Ixx + Iyy - Izz)/2)."},
        **steiner))))
    t1 = cx.run("coeffs", "problems/dantchev_table1.json")
    for k in "af":
        cx.set(f"p1.steiner.{k}_rel", c[k] / t1[k] - 1)
    # the slow mode, and eq. (39)'s value, for every reading of the leg's data
    for tag, shown in (("steiner", "docs/reproduction/jobs/p1_table1_steiner.json"),
                       ("slender", "docs/reproduction/jobs/p1_cones_slender.json"),
                       ("solid", "docs/reproduction/jobs/p1_cones_solid.json")):
        modes = cx.run("modes", cx.abs(shown), "--gravity", "9.8")
        cx.set(f"p1.data.omega.{tag}", modes["modes"][0]["omega"])
        co = cx.run("coeffs", cx.abs(shown))
        cx.set(f"p1.data.omega39.{tag}", math.sqrt(9.8 * co["e"] / (co["f"] + co["b"])))
    # six 20 s runs: precomputed for --fast
    slow = [f"p1.inertia.{fig}.{k}" for fig in ("fig3", "fig4")
            for k in ("cone_angle", "table_angle", "cone_half_slender", "cone_half_solid")]
    for fig in ("fig3", "fig4"):
        base = load(f"problems/dantchev_{fig}_swing.json")
        runs = {}
        for tag, limb in (("slender", p1_cone_limb("slender")), ("solid", p1_cone_limb("solid")), ("steiner", steiner)):
            sc = {"description": f"Paper 1's {fig} start with the {tag} leg.", "limb": limb, "scenario": base["scenario"]}
            shown = cx.write_input(f"p1_{fig}_{tag}.json", sc)
            if not cx.fast:
                runs[tag] = cx.run("simulate", cx.abs(shown))
        if cx.fast:
            continue
        table = {"samples": series[fig]}
        cx.set(f"p1.inertia.{fig}.cone_angle", max_angle_difference(runs["slender"], runs["solid"]))
        cx.set(f"p1.inertia.{fig}.table_angle", max_angle_difference(table, runs["steiner"]))
        cx.set(f"p1.inertia.{fig}.cone_half_slender", half_period_stats(
            [s["t"] for s in runs["slender"]["samples"]], [s["hip"] for s in runs["slender"]["samples"]])[0])
        cx.set(f"p1.inertia.{fig}.cone_half_solid", half_period_stats(
            [s["t"] for s in runs["solid"]["samples"]], [s["hip"] for s in runs["solid"]["samples"]])[0])
    if cx.fast:
        cx.precompute(slow)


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


TABLE2_ROWS = {"kin": [3.56, 3.50, 0.30, 0.10, 1.78, 1.28, 0.15, 0.15],
               "full": [6.50, 1.00, 0.25, 0.29, 3.00, 0.50, 0.15, 0.28]}
TABLE2_HEADER = ("m1a", "l1a", "m1b", "l1b", "m2a", "l2a", "m2b", "l2b")


def table2_orders(cx):
    """Paper 2's Table 2 under every column order its header allows: each link's four printed
    values assigned to that link's (ma, la, mb, lb) in any order, lb read as an offset or as an
    absolute position, both positions on the link. Returns the best order per row."""
    import itertools
    ref = point_mass_coefficients(**SYS_H)
    best = {}
    for row, vals in TABLE2_ROWS.items():
        keys = "abdefks" if row == "full" else "abdef"
        tried, results = 0, []
        for reading in ("offset", "absolute"):
            for pt in itertools.permutations(range(4)):
                for ps in itertools.permutations(range(4)):
                    th = [vals[i] for i in pt]
                    sh = [vals[4 + i] for i in ps]
                    p = dict(m1a=th[0], l1a=th[1], m1b=th[2], l1b=th[3], l1=0.6,
                             m2a=sh[0], l2a=sh[1], m2b=sh[2], l2b=sh[3], l2=0.5)
                    if reading == "absolute":
                        p["l1b"] -= p["l1a"]; p["l2b"] -= p["l2a"]
                    if not (0 <= p["l1a"] and 0 <= p["l1b"] and p["l1a"] + p["l1b"] <= 0.6 + 1e-12 and
                            0 <= p["l2a"] and 0 <= p["l2b"] and p["l2a"] + p["l2b"] <= 0.5 + 1e-12):
                        continue
                    tried += 1
                    co = point_mass_coefficients(**p)
                    err = max(abs(co[k] / ref[k] - 1) for k in keys)
                    results.append((err, reading, pt, ps, p))
        results.sort(key=lambda r: r[0])
        # equal printed values (the kinematic row's two 0.15) make some orders the same leg
        distinct, seen = [], set()
        for r in results:
            leg = tuple(round(r[4][k], 9) for k in sorted(r[4]))
            if leg not in seen:
                seen.add(leg); distinct.append(r)
        results = distinct
        cx.set(f"p2.t2order.{row}.tried", tried)
        cx.set(f"p2.t2order.{row}.legs", len(results))
        cx.set(f"p2.t2order.{row}.best_err", results[0][0])
        cx.set(f"p2.t2order.{row}.second_err", results[1][0])
        cx.set(f"p2.t2order.{row}.below5", sum(1 for r in results if r[0] < 0.05))
        best[row] = results[0]
    return best


def table2_reordered(cx):
    """The best order of each Table 2 row, checked by limbmatch: its coefficients, and the exact
    solution the printed (rounded) values come from."""
    best = table2_orders(cx)
    cx.t2legs = {}
    for row, (err, reading, pt, ps, p) in best.items():
        # the order, as the header's position of each printed value: 1-based, thigh then shank
        cx.set(f"p2.t2order.{row}.absolute", 1 if reading == "absolute" else 0)
        limb = {"thigh": {"length": 0.6, "masses": [{"mass": p["m1a"], "position": p["l1a"]},
                                                    {"mass": p["m1b"], "position": p["l1a"] + p["l1b"]}]},
                "shank": {"length": 0.5, "masses": [{"mass": p["m2a"], "position": p["l2a"]},
                                                    {"mass": p["m2b"], "position": p["l2a"] + p["l2b"]}]}}
        shown = cx.write_input(f"p2_table2_{row}_reordered.json", dict(
            {"description": f"Paper 2's Table 2 {row} row read as m1a m1b l1a l1b | m2a m2b l2a l2b (offsets)."}, **limb))
        cx.t2legs[row] = limb
        c = cx.run("coeffs", cx.abs(shown))
        for k in "abdefks":
            cx.set(f"p2.t2r.{row}.{k}", c[k])
            cx.set(f"p2.t2r.{row}.{k}_rel", c[k] / point_mass_coefficients(**SYS_H)[k] - 1)
        for var, v in p.items():
            cx.set(f"p2.t2r.{row}.var.{var}", v)
    # kinematic row: its positions on the 0.05 m grid, masses solved exactly ("masses")
    kp = best["kin"][4]
    j = load("problems/sys_h_kinematic.json")
    fr = j["design"]["thigh"]["free"] + j["design"]["shank"]["free"]
    for v, pos in zip(fr, (kp["l1a"], kp["l1b"], kp["l2a"], kp["l2b"])):
        v["position" if "position" in v else "offset"] = [pos, pos]
    j.update(description="Table 2's kinematic row, reordered: its four positions fixed, the masses solved exactly.",
             refine={"enabled": False}, objectives=["min_mass"])
    out = cx.run("search", cx.abs(cx.write_input("p2_table2_kin_solve.json", j)), "--force")
    cx.set("p2.t2r.kin.solved.solutions", out["solutions"])
    sv = out["sample"][0]["variables"]
    for k in ("m1a", "m1b", "m2a", "m2b"):
        cx.set(f"p2.t2r.kin.solved.{k}", sv[k])
    # full row: its masses, positions solved exactly ("positions", both roots)
    fp = best["full"][4]
    j = load("problems/sys_h_full.json")
    fr = j["design"]["thigh"]["free"] + j["design"]["shank"]["free"]
    for v, m in zip(fr, (fp["m1a"], fp["m1b"], fp["m2a"], fp["m2b"])):
        v["mass"] = [m, m]
    j["search"].update(solve="positions", mass_step=0.5, sample=100)
    j.update(description="Table 2's full row, reordered: its four masses fixed, the positions solved exactly.",
             refine={"enabled": False}, objectives=["min_mass"])
    out = cx.run("search", cx.abs(cx.write_input("p2_table2_full_solve.json", j)), "--force")
    cx.set("p2.t2r.full.solved.solutions", out["solutions"])
    near = min(out["sample"], key=lambda s: max(abs(s["variables"][k] - fp[k]) for k in ("l1a", "l1b", "l2a", "l2b")))
    for k in ("l1a", "l1b", "l2a", "l2b"):
        cx.set(f"p2.t2r.full.solved.{k}", near["variables"][k])


def count_positions_kinematic(strict, step=0.05):
    """The solve-positions kinematic count of the Sys H job, redone here so that the link sums
    can be strict (limbmatch's search closes them): masses on the grid, each link's two
    positions from its first and second moment (both roots, as limbmatch's
    solve_positions), within the job's bounds to limbmatch's 1e-9 L tie. Closed, it must give
    limbmatch_reproduce_count's count."""
    tie = 1e-9

    def grid(lo, hi):
        return [lo + i * step for i in range(int(math.floor((hi - lo) / step + 1e-9)) + 1)]

    def roots(m0, m1, S, J, L, first_hi, offset_hi):
        M = m0 + m1
        d2 = (J - S * S / M) * M / (m0 * m1)   # squared separation of the two masses
        if -tie * L * L < d2 < 0:
            d2 = 0.0
        if d2 < 0:
            return 0
        sep, centre, t, n = math.sqrt(d2), S / M, tie * L, 0
        for dl in ((sep, -sep) if sep > 0 else (0.0,)):
            r0, r1 = centre - m1 / M * dl, centre + m0 / M * dl
            if -t <= r0 <= first_hi + t and -t <= r1 - r0 <= offset_hi + t and -t <= r1 <= L + t \
                    and not (strict and r1 >= L - t):
                n += 1
        return n

    c = point_mass_coefficients(**SYS_H)
    shank = {}   # shank mass -> number of shank solutions with it
    for m2a in grid(0, 4.0):
        for m2b in grid(0, 3.0):
            if m2a and m2b:   # a zero mass with solved positions is degenerate (skipped)
                n = roots(m2a, m2b, c["d"], c["a"], 0.5, 0.2, 0.4)
                if n:
                    shank[m2a + m2b] = shank.get(m2a + m2b, 0) + n
    thigh = [(m1a, m1b) for m1a in grid(0, 8.0) for m1b in grid(0, 7.0) if m1a and m1b]
    total = 0
    for m2, mult in shank.items():
        S, J = c["e"] - m2 * 0.6, c["f"] - m2 * 0.36
        total += mult * sum(roots(m1a, m1b, S, J, 0.6, 0.4, 0.4) for m1a, m1b in thigh)
    return total


def strict_link(sol):
    """A solution with both link sums strictly inside their links (l1a + l1b < l1, l2a + l2b < l2)."""
    return sol["positions"]["m1b"] < 0.6 - 1e-9 and sol["positions"]["m2b"] < 0.5 - 1e-9


def count_readings(cx):
    """Section 4's counts in both directions the search supports, closed and strict link sums."""
    # grid positions, solve masses (the shipped jobs): every solution in the sample, then the strict filter
    for level in ("kinematic", "full"):
        j = load(f"problems/sys_h_{level}.json")
        j["search"]["sample"] = 100000
        j.update(refine={"enabled": False}, objectives=["min_mass"],
                 description=f"limbmatch's shipped {level} job with every solution in the sample.")
        out = cx.run("search", cx.abs(cx.write_input(f"p2_masses_{level}_all.json", j)), "--threads", "2", "--force")
        assert len(out["sample"]) == out["solutions"]
        kept = [x for x in out["sample"] if strict_link(x)]
        cx.set(f"p2.cnt.masses.{level}.closed", out["solutions"])
        cx.set(f"p2.cnt.masses.{level}.strict", len(kept))
        if level == "kinematic":
            # Table 2's kinematic row (reordered) among them, strict link sums kept
            t2 = (0.30, 0.40, 0.15, 0.30)
            cx.set("p2.t2r.kin.in_grid", 1 if any(all(abs(x["positions"][k] - v) < 1e-9 for k, v in zip(
                ("m1a", "m1b", "m2a", "m2b"), t2)) for x in kept) else 0)
        if level == "full":
            cx.set("p2.cnt.masses.full.strict_l2b", len({round(x["variables"]["l2b"], 9) for x in kept}))
    # grid masses at the text's 0.05 step, solve positions (both roots); slow, so precomputed for --fast
    names = ["p2.cnt.positions.kinematic.points", "p2.cnt.positions.kinematic.closed",
             "p2.cnt.positions.kinematic.python_closed", "p2.cnt.positions.kinematic.strict",
             "p2.cnt.positions.kinematic.degenerate", "p2.cnt.positions.full.points",
             "p2.cnt.positions.full.closed", "p2.cnt.positions.full.strict",
             "p2.cnt.positions.full.l2b", "p2.cnt.positions.full.strict_l2b"]
    jobs = {}
    for level in ("kinematic", "full"):
        j = load(f"problems/sys_h_{level}.json")
        j["search"].update(solve="positions", mass_step=0.05, sample=100000 if level == "full" else 1)
        j.update(refine={"enabled": False}, objectives=["min_mass"],
                 description=f"Sys H {level}, masses on a 0.05 kg grid, positions solved exactly (both roots).")
        jobs[level] = cx.write_input(f"p2_positions_{level}.json", j)
    if cx.fast:
        cx.precompute(names)
        return
    r = cx.count(cx.abs(jobs["kinematic"]))
    cx.set("p2.cnt.positions.kinematic.points", r["points"])
    cx.set("p2.cnt.positions.kinematic.closed", r["solutions"])
    cx.set("p2.cnt.positions.kinematic.degenerate", r["degenerate"])
    closed = count_positions_kinematic(False)
    if closed != r["solutions"]:
        sys.exit(f"reproduce: the generator's solve-positions count {closed} is not limbmatch's {r['solutions']}")
    cx.set("p2.cnt.positions.kinematic.python_closed", closed)
    cx.set("p2.cnt.positions.kinematic.strict", count_positions_kinematic(True))
    out = cx.run("search", cx.abs(jobs["full"]), "--threads", "2", "--force")
    assert len(out["sample"]) == out["solutions"]
    kept = [x for x in out["sample"] if strict_link(x)]
    cx.set("p2.cnt.positions.full.points", out["points"])
    cx.set("p2.cnt.positions.full.closed", out["solutions"])
    cx.set("p2.cnt.positions.full.strict", len(kept))
    cx.set("p2.cnt.positions.full.l2b", len({round(x["variables"]["l2b"], 9) for x in out["sample"]}))
    cx.set("p2.cnt.positions.full.strict_l2b", len({round(x["variables"]["l2b"], 9) for x in kept}))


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
    # the same against Sys H's ratio 15/7 rounded to 2.14
    cx.set("p2.kin.min_ratio_pct_214", 100 * (1 - best["min_ratio"]["design"]["mass_ratio"] / 2.14))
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
                assert len(out["sample"]) == out["solutions"]
                kept = [x for x in out["sample"] if strict_link(x)]
                cx.set(name + ".strict", len(kept))
                cx.set(name + ".strict_l2b", len({round(x["variables"]["l2b"], 9) for x in kept}))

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
             "full": limb_from_design(fd["variables"], fd["positions"]),
             "t2kin": cx.t2legs["kin"], "t2full": cx.t2legs["full"]}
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
        for lk in ("kin", "full", "t2kin", "t2full"):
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
    paper1_data(cx, series)
    kin, full = paper2(cx)
    table2_reordered(cx)
    count_readings(cx)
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
