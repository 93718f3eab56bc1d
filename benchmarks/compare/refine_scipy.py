"""Minimum total mass of a kinematic twin of Sys H with scipy's SLSQP.

The design space of problems/sys_h_kinematic.json: x = (m1a, l1a, m1b, l1b,
m2a, l2a, m2b, l2b), l1b and l2b measured from the previous mass, every
variable in [0, 2x its Sys H value], each mass on its link. Constraints: the
relative residuals of a, d, e, f vanish (b = d l1 and h are implied by the
fixed lengths); objective: total mass. Analytic gradients throughout; the
start is Sys H itself, as in benchmarks/refine_bench.cpp.

    /usr/bin/python3 benchmarks/compare/refine_scipy.py [--repeats N]

prints one JSON object: per-repeat wall and CPU times of one solve, the optimum, the
residuals and scipy's status.
"""
import argparse
import json
import sys
import time

import numpy as np
from scipy.optimize import minimize

L1, L2 = 0.6, 0.5
START = np.array([4.0, 0.2, 3.5, 0.2, 2.0, 0.1, 1.5, 0.2])
BOUNDS = [(0, 8.0), (0, 0.4), (0, 7.0), (0, 0.4), (0, 4.0), (0, 0.2), (0, 3.0), (0, 0.4)]


def coefficients(x):
    m1a, l1a, m1b, l1b, m2a, l2a, m2b, l2b = x
    r1b, r2b = l1a + l1b, l2a + l2b
    m2 = m2a + m2b
    a = m2a * l2a ** 2 + m2b * r2b ** 2
    d = m2a * l2a + m2b * r2b
    e = m1a * l1a + m1b * r1b + m2 * L1
    f = m1a * l1a ** 2 + m1b * r1b ** 2 + m2 * L1 ** 2
    return np.array([a, d, e, f])


def coefficients_jacobian(x):
    m1a, l1a, m1b, l1b, m2a, l2a, m2b, l2b = x
    r1b, r2b = l1a + l1b, l2a + l2b
    J = np.zeros((4, 8))
    # a = m2a l2a^2 + m2b (l2a + l2b)^2
    J[0, 4] = l2a ** 2
    J[0, 5] = 2 * m2a * l2a + 2 * m2b * r2b
    J[0, 6] = r2b ** 2
    J[0, 7] = 2 * m2b * r2b
    # d = m2a l2a + m2b (l2a + l2b)
    J[1, 4] = l2a
    J[1, 5] = m2a + m2b
    J[1, 6] = r2b
    J[1, 7] = m2b
    # e = m1a l1a + m1b (l1a + l1b) + (m2a + m2b) l1
    J[2, 0] = l1a
    J[2, 1] = m1a + m1b
    J[2, 2] = r1b
    J[2, 3] = m1b
    J[2, 4] = J[2, 6] = L1
    # f = m1a l1a^2 + m1b (l1a + l1b)^2 + (m2a + m2b) l1^2
    J[3, 0] = l1a ** 2
    J[3, 1] = 2 * m1a * l1a + 2 * m1b * r1b
    J[3, 2] = r1b ** 2
    J[3, 3] = 2 * m1b * r1b
    J[3, 4] = J[3, 6] = L1 ** 2
    return J


def solve(target, start=START):
    scale = np.abs(target)
    mass_grad = np.array([1.0, 0, 1.0, 0, 1.0, 0, 1.0, 0])
    link_rows = np.array([[0, -1 / L1, 0, -1 / L1, 0, 0, 0, 0],
                          [0, 0, 0, 0, 0, -1 / L2, 0, -1 / L2]])
    cons = [
        {"type": "eq", "fun": lambda x: (coefficients(x) - target) / scale,
         "jac": lambda x: coefficients_jacobian(x) / scale[:, None]},
        # each mass on its link: (l1a + l1b) / l1 <= 1, (l2a + l2b) / l2 <= 1
        {"type": "ineq", "fun": lambda x: np.array([1 - (x[1] + x[3]) / L1, 1 - (x[5] + x[7]) / L2]),
         "jac": lambda x: link_rows},
    ]
    return minimize(lambda x: float(x[0] + x[2] + x[4] + x[6]), start, jac=lambda x: mass_grad,
                    method="SLSQP", bounds=BOUNDS, constraints=cons,
                    options={"ftol": 1e-12, "maxiter": 500})


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeats", type=int, default=20)
    args = p.parse_args()
    target = coefficients(START)
    times, cpu, res = [], [], None
    for _ in range(max(1, args.repeats)):
        t0, c0 = time.perf_counter(), time.process_time()
        res = solve(target)
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    x = res.x
    resid = np.abs(coefficients(x) - target) / np.abs(target)
    lo = np.array([b[0] for b in BOUNDS])
    hi = np.array([b[1] for b in BOUNDS])
    viol = max(0.0, float(np.max(lo - x)), float(np.max(x - hi)), (x[1] + x[3]) - L1,
               (x[5] + x[7]) - L2)
    json.dump({"seconds": times, "cpu_seconds": cpu, "success": bool(res.success), "message": res.message,
               "iterations": int(res.nit), "evaluations": int(res.nfev),
               "mass_kg": float(res.fun), "x": x.tolist(), "max_residual": float(resid.max()),
               "max_violation": viol}, sys.stdout)
    print()


if __name__ == "__main__":
    main()
