"""A swing file (problems/sys_h_swing.json by default) as a researcher would
script it with scipy.

The file gives everything: the limb's point masses, the initial state, the
duration, the sample interval, gravity, the knee stop, the surfaces (walls and
ground) and the tolerance. The hybrid swing of docs/model.md: free double
pendulum (absolute angles theta1, phi from the downward vertical), knee lock
when kappa = theta1 - phi reaches 0 while decreasing (plastic impact conserving
angular momentum about the hip), the locked 1-DoF pendulum, unlock when the free
equations give kappa'' > 0 at kappa = kappa' = 0, and foot impacts with each
surface (impulse along its normal with restitution e; a locked knee with
"knee": "rigid" stays locked, theta1'+ = -e theta1'-). Integrated with
solve_ivp(DOP853), restarted at every event. At every sample time (as
limbmatch's samples: every sample_interval and the end) it reports the state,
the accelerations, the hip and knee forces, the energy and the foot position.

    /usr/bin/python3 benchmarks/compare/swing_scipy.py [--file F] [--repeats N] [--tol 1e-10]

prints one JSON object: per-repeat wall and CPU times of one trajectory, the final
state, the events, the sample count and the right-hand-side evaluations.
"""
import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

REPO = Path(__file__).resolve().parents[2]
AT_ZERO = 1e-9  # limbmatch's "at the boundary now" (src/sim/event_location.hpp)


def coefficients(thigh, shank, l1):
    m1 = sum(m for m, _ in thigh)
    s1 = sum(m * r for m, r in thigh)
    j1 = sum(m * r * r for m, r in thigh)
    m2 = sum(m for m, _ in shank)
    s2 = sum(m * r for m, r in shank)
    j2 = sum(m * r * r for m, r in shank)
    a, d = j2, s2
    return dict(a=a, b=d * l1, d=d, e=s1 + m2 * l1, f=j1 + m2 * l1 * l1, k=m1 + m2, s=m2)


def load(path):
    doc = json.loads(Path(path).read_text())
    limb, sc = doc["limb"], doc["scenario"]
    for link in ("thigh", "shank"):
        if limb[link].get("segments"):
            raise SystemExit(f"{path}: limb.{link}.segments: this comparator takes point masses only")
    masses = {k: [(m["mass"], m["position"]) for m in limb[k]["masses"]] for k in ("thigh", "shank")}
    l1, l2 = limb["thigh"]["length"], limb["shank"]["length"]
    surfaces = []
    for i, s in enumerate(sc.get("surfaces", [])):
        knee = s.get("knee", "rigid")
        if knee != "rigid":
            raise SystemExit(f"{path}: scenario.surfaces[{i}].knee: only rigid is scripted here")
        if s["kind"] == "wall":
            point, normal = (s["x"], 0.0), (-1.0 if s["x"] > 0 else 1.0, 0.0)
        elif s["kind"] == "ground":
            point, normal = (0.0, s["y"]), (0.0, 1.0)
        else:
            raise SystemExit(f"{path}: scenario.surfaces[{i}].kind: {s['kind']} is not scripted here")
        surfaces.append(dict(point=point, normal=normal, e=s.get("restitution", 0.0)))
    if sc.get("torques"):
        raise SystemExit(f"{path}: scenario.torques: this comparator swings passively")
    tol = sc.get("tolerance", {})
    return dict(c=coefficients(masses["thigh"], masses["shank"], l1), l1=l1, l2=l2,
                init=sc["initial"], duration=sc["duration"], interval=sc["sample_interval"],
                g=sc.get("gravity", 9.81), knee_lock=sc.get("knee_lock", True), surfaces=surfaces,
                rtol=tol.get("relative", 1e-10), atol=tol.get("absolute", 1e-10))


def make_model(c, l1, l2, g):
    a, b, d, e, f, k, s = (c[n] for n in "abdefks")
    locked_inertia = f + a + 2.0 * b

    def free_acc(th, ph, thd, phd):
        kap = th - ph
        cs, sn = np.cos(kap), np.sin(kap)
        m12 = b * cs
        r1 = -(b * sn * phd * phd) - g * e * np.sin(th)
        r2 = b * sn * thd * thd - g * d * np.sin(ph)
        det = f * a - m12 * m12
        return (a * r1 - m12 * r2) / det, (f * r2 - m12 * r1) / det

    def free_rhs(t, y):
        th1dd, phdd = free_acc(y[0], y[1], y[2], y[3])
        return [y[2], y[3], th1dd, phdd]

    def locked_acc(th):
        return -g * (e + d) * np.sin(th) / locked_inertia

    def locked_rhs(t, y):
        return [y[1], locked_acc(y[0])]

    def unlock_value(th, om):  # kappa'' of the free equations at kappa = kappa' = 0
        th1dd, phdd = free_acc(th, th, om, om)
        return th1dd - phdd

    def mass(kap):
        bc = b * math.cos(kap)
        return np.array([[f, bc], [bc, a]])

    def foot(th, ph):
        return l1 * np.sin(th) + l2 * np.sin(ph), -l1 * np.cos(th) - l2 * np.cos(ph)

    def derived(th, ph, thd, phd, thdd, phdd):
        """Samples' extras: hip and knee forces (Newton on the leg and the shank), energy, foot."""
        u1 = np.array([np.sin(th), -np.cos(th)]); t1 = np.array([np.cos(th), np.sin(th)])
        u2 = np.array([np.sin(ph), -np.cos(ph)]); t2 = np.array([np.cos(ph), np.sin(ph)])
        u1dd = thdd * t1 - thd * thd * u1
        u2dd = phdd * t2 - phd * phd * u2
        up = np.array([np.zeros_like(th), np.ones_like(th)])
        hip = e * u1dd + d * u2dd + k * g * up
        knee = s * l1 * u1dd + d * u2dd + s * g * up
        bc = b * np.cos(th - ph)
        energy = 0.5 * f * thd * thd + bc * thd * phd + 0.5 * a * phd * phd \
            - g * (e * np.cos(th) + d * np.cos(ph))
        return dict(hip=hip, knee=knee, hip_link=((hip * u1).sum(0), (hip * t1).sum(0)),
                    knee_link=((knee * u2).sum(0), (knee * t2).sum(0)), energy=energy,
                    foot=foot(th, ph))

    return dict(free_acc=free_acc, free_rhs=free_rhs, locked_acc=locked_acc, locked_rhs=locked_rhs,
                unlock_value=unlock_value, mass=mass, foot=foot, derived=derived)


def simulate(p, max_events=100):
    m = make_model(p["c"], p["l1"], p["l2"], p["g"])
    l1, l2 = p["l1"], p["l2"]
    init, T, dt_s = p["init"], p["duration"], p["interval"]
    y = [init["hip"], init["hip"] - init["knee"], init["hip_rate"], init["hip_rate"] - init["knee_rate"]]
    n_last = int(math.floor(T / dt_s + 1e-9))
    grid = np.minimum(np.arange(n_last + 1) * dt_s, T)

    def gap(sf, locked):
        # Locked, the shank hangs on the thigh's angle (phi = theta1).
        shank = 0 if locked else 1
        def ev(t, x):
            px, py = m["foot"](x[0], x[shank])
            return sf["normal"][0] * (px - sf["point"][0]) + sf["normal"][1] * (py - sf["point"][1])
        ev.terminal, ev.direction = True, -1
        return ev

    def lock_event(t, x):  # kappa
        return x[0] - x[1]
    lock_event.terminal, lock_event.direction = True, -1

    def unlock_event(t, x):
        return m["unlock_value"](x[0], x[1])
    unlock_event.terminal, unlock_event.direction = True, 1

    free_events = ([lock_event] if p["knee_lock"] else []) + [gap(s, False) for s in p["surfaces"]]
    locked_events = [unlock_event] + [gap(s, True) for s in p["surfaces"]]
    t, locked = 0.0, False
    events, nfev, samples = [], 0, []

    def keep_samples(sol, was_locked):
        if sol.t.size == 0:
            return
        ys = sol.y
        if was_locked:
            th, om = ys[0], ys[1]
            acc = m["locked_acc"](th)
            st = (th, th, om, om, acc, acc)
        else:
            th1dd, phdd = m["free_acc"](ys[0], ys[1], ys[2], ys[3])
            st = (ys[0], ys[1], ys[2], ys[3], th1dd, phdd)
        samples.append((sol.t, st, m["derived"](*st)))

    def contact(x, sf, was_locked):
        """Foot impact on surface sf: the new (theta1', phi') and the lock."""
        if was_locked:  # "knee": "rigid": the straight leg's 1-DoF law
            om = -sf["e"] * x[2]
            return [x[0], x[0], om, om], True
        n = np.array(sf["normal"])
        jn = np.array([l1 * (n[0] * math.cos(x[0]) + n[1] * math.sin(x[0])),
                       l2 * (n[0] * math.cos(x[1]) + n[1] * math.sin(x[1]))])
        mi = np.linalg.solve(m["mass"](x[0] - x[1]), jn)
        qd = np.array(x[2:])
        P = -(1.0 + sf["e"]) * jn.dot(qd) / jn.dot(mi)
        qd = qd + P * mi
        return [x[0], x[1], qd[0], qd[1]], False

    def lock(x):
        M = m["mass"](0.0)
        om = (M @ np.array(x[2:])).sum() / M.sum()
        return [x[0], x[0], om, om]

    first = True
    while t < T and len(events) < max_events:
        # The sample times of this stretch: after t (from t on the first).
        t_eval = grid[(grid >= t) if first else (grid > t)]
        if not locked:
            sol = solve_ivp(m["free_rhs"], (t, T), y, method="DOP853", rtol=p["rtol"],
                            atol=p["atol"], events=free_events, t_eval=t_eval)
        else:
            sol = solve_ivp(m["locked_rhs"], (t, T), [y[0], y[2]], method="DOP853",
                            rtol=p["rtol"], atol=p["atol"], events=locked_events, t_eval=t_eval)
        nfev += sol.nfev
        if sol.status == -1:
            raise RuntimeError(sol.message)
        if sol.status == 0:  # reached the end
            keep_samples(sol, locked)
            t = float(sol.t[-1])
            ye = sol.y[:, -1]
            y = list(ye) if not locked else [ye[0], ye[0], ye[1], ye[1]]
            break
        hits = [(float(te[0]), i) for i, te in enumerate(sol.t_events) if len(te)]
        te, which = min(hits)
        keep_samples(sol, locked)
        first = False
        ye = sol.y_events[which][0]
        x = list(ye) if not locked else [ye[0], ye[0], ye[1], ye[1]]
        t = te
        if not locked and p["knee_lock"] and which == 0:
            y, locked = lock(x), True
            events.append({"kind": "knee_lock", "t": t})
        elif locked and which == 0:
            y, locked = x, False
            events.append({"kind": "knee_unlock", "t": t})
        else:
            sf = p["surfaces"][which - (1 if (locked or p["knee_lock"]) else 0)]
            y, locked = contact(x, sf, locked)
            events.append({"kind": "contact", "t": t})
            # A free knee that leaves the impact closing at full extension locks.
            if not locked and p["knee_lock"] and y[0] - y[1] <= AT_ZERO and y[2] - y[3] < 0:
                y, locked = lock(y), True
                events.append({"kind": "knee_lock", "t": t})
        # The stop cannot hold a knee the free equations would flex.
        if locked and m["unlock_value"](y[0], y[2]) > 0.0:
            locked = False
            events.append({"kind": "knee_unlock", "t": t})
    n_samples = sum(len(ts) for ts, _, _ in samples)
    return {"final": {"theta1": y[0], "phi": y[1], "theta1_rate": y[2], "phi_rate": y[3]},
            "final_locked": locked, "end_time": t, "events": events, "rhs_evaluations": nfev,
            "samples": n_samples}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--file", default=str(REPO / "problems" / "sys_h_swing.json"),
                   help="a limbmatch simulation file (limb with point masses + scenario)")
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--tol", type=float, default=None,
                   help="rtol = atol instead of the file's tolerance (the tight reference)")
    args = p.parse_args()
    prob = load(args.file)
    if args.tol is not None:
        prob["rtol"] = prob["atol"] = args.tol
    times, cpu, out = [], [], None
    for _ in range(max(1, args.repeats)):
        t0, c0 = time.perf_counter(), time.process_time()
        out = simulate(prob)
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    out["seconds"] = times
    out["cpu_seconds"] = cpu
    out["file"] = args.file
    out["tolerance"] = {"relative": prob["rtol"], "absolute": prob["atol"]}
    json.dump(out, sys.stdout)
    print()


if __name__ == "__main__":
    main()
