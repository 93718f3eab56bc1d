"""Brute-force count of kinematic Sys H twins on a position grid, in numpy.

The eliminate method of a design job with two free masses per link (e.g.
problems/sys_h_kinematic.json): every position variable on a grid of `step`,
the four masses solved exactly from a, d (shank) and e, f (thigh, given the
shank mass M2), and a tuple counts when every mass lies within its range.
Every one of the grid's position tuples is decided: a shank tuple whose own
masses are out of range fails for every thigh tuple, so it is dropped once;
every other (thigh tuple, shank tuple) pair is tested, vectorised, a block of
thigh tuples against all those shank tuples at a time.

Bounds are settled with limbmatch's one tie tolerance (1e-9 of the bound's
scale, design_space.hpp), so exact ties count alike.

    /usr/bin/python3 benchmarks/compare/count_numpy.py JOB.json --step 0.005 [--repeats N]

prints one JSON object: per-repeat wall and CPU times, the count and the tuples tested.
"""
import argparse
import json
import sys
import time

import numpy as np

TIE = 1e-9


def grid(lo, hi, step):
    n = int(np.floor((hi - lo) / step + 1e-9)) + 1
    return lo + np.arange(n) * step


def link_moments(masses):
    return (sum(m["mass"] for m in masses), sum(m["mass"] * m["position"] for m in masses),
            sum(m["mass"] * m["position"] ** 2 for m in masses))


def load(job_file):
    job = json.load(open(job_file))
    ref = job["reference"]
    l1, l2 = ref["thigh"]["length"], ref["shank"]["length"]
    M1, S1, J1 = link_moments(ref["thigh"]["masses"])
    M2, S2, J2 = link_moments(ref["shank"]["masses"])
    target = dict(a=J2, d=S2, e=S1 + M2 * l1, f=J1 + M2 * l1 * l1)
    links = []
    for name, length in (("thigh", l1), ("shank", l2)):
        free = job["design"][name]["free"]
        if len(free) != 2 or job["design"][name].get("fixed"):
            raise SystemExit("count_numpy: two free masses per link and no fixed parts only")
        links.append(dict(length=length, masses=[tuple(fm["mass"]) for fm in free],
                          ranges=[tuple(fm.get("position", fm.get("offset"))) for fm in free],
                          offset=["offset" in fm for fm in free]))
    return target, links


def link_positions(link, step):
    """Absolute positions (r0, r1) of every admissible position tuple, flattened."""
    L = link["length"]
    ptie = TIE * max(1.0, L)
    p0 = grid(*link["ranges"][0], step)
    p1 = grid(*link["ranges"][1], step)
    P0, P1 = np.meshgrid(p0, p1, indexing="ij")
    r0 = P0
    r1 = P0 + P1 if link["offset"][1] else P1
    ok = (r0 >= -ptie) & (r0 <= L + ptie) & (r1 >= -ptie) & (r1 <= L + ptie)
    det = r0 * r1 * (r1 - r0)
    ok &= np.abs(det) > 1e-12 * L ** 3  # two masses at one point, or one at the joint
    return r0[ok], r1[ok], P0.size


def solve_two(r0, r1, S, J):
    det = r0 * r1 * (r1 - r0)
    return (r1 * r1 * S - r1 * J) / det, (r0 * J - r0 * r0 * S) / det


def in_range(m, bounds):
    lo, hi = bounds
    tie = TIE * max(1.0, abs(hi))
    return (m >= lo - tie) & (m <= hi + tie)


def count(target, links, step, block=4_000_000):
    thigh, shank = links
    l1 = thigh["length"]
    s0, s1, shank_tuples = link_positions(shank, step)
    m2a, m2b = solve_two(s0, s1, target["d"], target["a"])
    ok = in_range(m2a, shank["masses"][0]) & in_range(m2b, shank["masses"][1])
    M2 = (m2a + m2b)[ok]
    t0, t1, thigh_tuples = link_positions(thigh, step)
    total = 0
    rows = max(1, block // max(1, M2.size))
    S = target["e"] - M2[None, :] * l1
    J = target["f"] - M2[None, :] * l1 * l1
    for i in range(0, t0.size, rows):
        r0 = t0[i:i + rows, None]
        r1 = t1[i:i + rows, None]
        m1a, m1b = solve_two(r0, r1, S, J)
        total += int(np.count_nonzero(in_range(m1a, thigh["masses"][0]) &
                                      in_range(m1b, thigh["masses"][1])))
    return total, thigh_tuples * shank_tuples


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("job")
    p.add_argument("--step", type=float, required=True, help="position grid step [m]")
    p.add_argument("--repeats", type=int, default=3)
    args = p.parse_args()
    target, links = load(args.job)
    times, cpu, n, tuples = [], [], 0, 0
    for _ in range(max(1, args.repeats)):
        t0, c0 = time.perf_counter(), time.process_time()
        n, tuples = count(target, links, args.step)
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    json.dump({"seconds": times, "cpu_seconds": cpu, "solutions": n, "tuples": tuples, "step": args.step}, sys.stdout)
    print()


if __name__ == "__main__":
    main()
