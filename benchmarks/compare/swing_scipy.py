"""The Sys H swing as a researcher would script it with scipy.

The hybrid swing of docs/model.md: free double pendulum (absolute angles theta1,
phi from the downward vertical), knee lock when kappa = theta1 - phi reaches 0
while decreasing (plastic impact conserving angular momentum about the hip),
the locked 1-DoF pendulum, and unlock when the free equations give
kappa'' > 0 at kappa = kappa' = 0. Integrated with solve_ivp(DOP853),
restarted at every event.

    /usr/bin/python3 benchmarks/compare/swing_scipy.py [--repeats N] [--tol 1e-10]

prints one JSON object: per-repeat wall and CPU times of one trajectory, the final
state, the events and the right-hand-side evaluations.
"""
import argparse
import json
import math
import sys
import time

from scipy.integrate import solve_ivp

G = 9.81

# Sys H (problems/sys_h.json): point masses (mass, distance from the proximal joint).
THIGH = [(4.0, 0.2), (3.5, 0.4)]
SHANK = [(2.0, 0.1), (1.5, 0.3)]
L1, L2 = 0.6, 0.5


def coefficients(thigh, shank, l1):
    m1 = sum(m for m, _ in thigh)
    s1 = sum(m * r for m, r in thigh)
    j1 = sum(m * r * r for m, r in thigh)
    m2 = sum(m for m, _ in shank)
    s2 = sum(m * r for m, r in shank)
    j2 = sum(m * r * r for m, r in shank)
    a, d = j2, s2
    return dict(a=a, b=d * l1, d=d, e=s1 + m2 * l1, f=j1 + m2 * l1 * l1, k=m1 + m2, s=m2)


def make_model(c, g=G):
    a, b, d, e, f = c["a"], c["b"], c["d"], c["e"], c["f"]
    locked_inertia = f + a + 2.0 * b

    def free_acc(th, ph, thd, phd):
        k = th - ph
        cs, sn = math.cos(k), math.sin(k)
        m12 = b * cs
        r1 = -(b * sn * phd * phd) - g * e * math.sin(th)
        r2 = b * sn * thd * thd - g * d * math.sin(ph)
        det = f * a - m12 * m12
        return (a * r1 - m12 * r2) / det, (f * r2 - m12 * r1) / det

    def free_rhs(t, y):
        th1dd, phdd = free_acc(y[0], y[1], y[2], y[3])
        return [y[2], y[3], th1dd, phdd]

    def locked_rhs(t, y):
        return [y[1], -g * (e + d) * math.sin(y[0]) / locked_inertia]

    def lock_event(t, y):  # kappa
        return y[0] - y[1]
    lock_event.terminal = True
    lock_event.direction = -1

    def unlock_event(t, y):  # kappa'' of the free equations at kappa = kappa' = 0
        th1dd, phdd = free_acc(y[0], y[0], y[1], y[1])
        return th1dd - phdd
    unlock_event.terminal = True
    unlock_event.direction = 1

    def impact(th, thd, phd):
        cs = math.cos(th - th)  # kappa = 0 at impact
        return ((f + b * cs) * thd + (a + b * cs) * phd) / locked_inertia

    return free_rhs, locked_rhs, lock_event, unlock_event, impact, unlock_event


def simulate(c, y0, duration, rtol, atol, max_events=100):
    free_rhs, locked_rhs, lock_event, unlock_event, impact, _ = make_model(c)
    t, y, locked = 0.0, list(y0), False
    events, nfev = [], 0
    while t < duration and len(events) < max_events:
        if not locked:
            sol = solve_ivp(free_rhs, (t, duration), y, method="DOP853", rtol=rtol, atol=atol,
                            events=lock_event)
        else:
            sol = solve_ivp(locked_rhs, (t, duration), [y[0], y[2]], method="DOP853", rtol=rtol,
                            atol=atol, events=unlock_event)
        nfev += sol.nfev
        if sol.status == -1:
            raise RuntimeError(sol.message)
        if sol.status == 0:  # reached the end
            t = float(sol.t[-1])
            ye = sol.y[:, -1]
            y = list(ye) if not locked else [ye[0], ye[0], ye[1], ye[1]]
            break
        t = float(sol.t_events[0][0])
        ye = sol.y_events[0][0]
        if not locked:
            om = impact(ye[0], ye[2], ye[3])
            y = [ye[0], ye[0], om, om]
            locked = True
            events.append({"kind": "knee_lock", "t": t})
            # The stop cannot hold a knee the free equations would flex.
            if unlock_event(t, [y[0], om]) > 0.0:
                locked = False
                events.append({"kind": "knee_unlock", "t": t})
        else:
            y = [ye[0], ye[0], ye[1], ye[1]]
            locked = False
            events.append({"kind": "knee_unlock", "t": t})
    return {"final": {"theta1": y[0], "phi": y[1], "theta1_rate": y[2], "phi_rate": y[3]},
            "final_locked": locked, "end_time": t, "events": events, "rhs_evaluations": nfev}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--tol", type=float, default=1e-10)
    p.add_argument("--duration", type=float, default=2.0)
    args = p.parse_args()
    c = coefficients(THIGH, SHANK, L1)
    hip, knee, hip_rate, knee_rate = -0.349066, 0.698132, 0.5, 0.0
    y0 = [hip, hip - knee, hip_rate, hip_rate - knee_rate]
    times, cpu, out = [], [], None
    for _ in range(max(1, args.repeats)):
        t0, c0 = time.perf_counter(), time.process_time()
        out = simulate(c, y0, args.duration, args.tol, args.tol)
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    out["seconds"] = times
    out["cpu_seconds"] = cpu
    out["tolerance"] = args.tol
    json.dump(out, sys.stdout)
    print()


if __name__ == "__main__":
    main()
