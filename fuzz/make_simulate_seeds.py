#!/usr/bin/env python3
"""Writes the seeds of the simulate harness (fuzz/corpus/simulate/) in the
byte format its Decoder reads (fuzz/simulate.cpp): numbers as two big-endian
bytes spread over the harness's ranges, counts and flags as one byte. Each
seed is a complete limb and scenario; the empty input is the Sys H swing."""
import math
import os
import sys

CODES = 65520
EXTREME = {"0": 0, "-0": 1, "tiny": 2, "-tiny": 3, "huge": 4, "-huge": 5, "inf": 6,
           "-inf": 7, "nan": 8, "denorm": 9}


class Writer:
    def __init__(self):
        self.out = bytearray()

    def number(self, lo, hi, x):
        if isinstance(x, str):
            v = CODES + EXTREME[x]
        else:
            v = round((x - lo) / (hi - lo) * (CODES - 1))
            v = min(max(v, 0), CODES - 1)
        self.out += bytes([v >> 8, v & 0xFF])

    def magnitude(self, lo, hi, x):
        self.number(lo, hi, x if isinstance(x, str) else math.log10(x))

    def count(self, n):
        self.out.append(n)

    def flag(self, b):
        self.out.append(1 if b else 0)


def link(w, length, masses=(), segments=()):
    w.number(0.0, 2.0, length)
    if isinstance(length, str):
        length = 1.0  # positions below are then fractions
    w.count(len(masses))
    for m, p in masses:
        w.number(-1.0, 100.0, m)
        w.number(-0.05, 1.05, p / length)
    w.count(len(segments))
    for m, c, i in segments:
        w.number(-1.0, 100.0, m)
        w.number(-0.05, 1.05, c / length)
        w.number(-0.1, 5.0, i)


def seed(thigh=(0.6, [(4.0, 0.2), (3.5, 0.4)], []), shank=(0.5, [(2.0, 0.1), (1.5, 0.3)], []),
         initial=(-0.349066, 0.698132, 0.5, 0.0), duration=2.0, interval=0.01, gravity=9.81,
         lock=True, surfaces=(("wall", 0.3, 0.0, False),), tol=(1e-10, 1e-10), stepper=0,
         first_contact=False, after_events=0, max_events=100, max_step=0.05, budget=255,
         torques=(), bodies=True):
    w = Writer()
    link(w, *thigh)
    link(w, *shank)
    for (lo, hi), x in zip([(-math.pi, math.pi), (-0.5, math.pi), (-50, 50), (-50, 50)], initial):
        w.number(lo, hi, x)
    w.number(-0.1, 3.0, duration)
    w.number(1e-3, 0.5, interval)
    w.number(-1.0, 30.0, gravity)
    w.flag(lock)
    w.count(len(surfaces))
    for s in surfaces:
        kind = s[0]
        if kind == "wall":
            w.count(0)
            w.number(-3.0, 3.0, s[1])
            rest = s[2:]
        elif kind == "ground":
            w.count(1)
            w.number(-4.0, 0.5, s[1])
            rest = s[2:]
        else:
            w.count(2)
            w.number(-3.0, 3.0, s[1])
            w.number(-3.0, 3.0, s[2])
            w.number(-math.pi, math.pi, s[3])
            rest = s[4:]
        w.number(-0.1, 1.1, rest[0])
        w.flag(rest[1])
    w.magnitude(-16.0, 0.1, tol[0])
    w.magnitude(-16.0, 0.1, tol[1])
    w.count(stepper)
    w.flag(first_contact)
    w.count(after_events + 1)
    w.count(max_events)
    w.magnitude(-4.0, 0.0, max_step)
    w.count(budget)
    w.count(len(torques))
    if torques:
        w.number(-1.0, 1.0, torques[0][0])
        for i, (t, hip, knee) in enumerate(torques):
            w.number(-300.0, 300.0, hip)
            w.number(-300.0, 300.0, knee)
            w.number(-0.1, 1.0, torques[i + 1][0] - t if i + 1 < len(torques) else 0.1)
    w.flag(bodies)
    return bytes(w.out)


DANTCHEV = dict(thigh=(0.51, [], [(11.0, 0.211, 0.632142 - 11.0 * 0.211 ** 2)]),
                shank=(0.372, [], [(3.3, 0.166, 0.11243 - 3.3 * 0.166 ** 2)]))

SEEDS = {
    "sys_h_wall": seed(),
    "sys_h_wall_coefficients": seed(bodies=False),
    "sys_h_free_no_lock": seed(lock=False, surfaces=()),
    "sys_h_first_contact": seed(first_contact=True),
    "sys_h_elastic_ground_impulse": seed(surfaces=(("ground", -1.05, 1.0, True),),
                                         initial=(0.6, 0.0, -2.0, 0.0)),
    "sys_h_half_plane": seed(surfaces=(("half_plane", 0.3, -0.8, 2.5, 0.5, True),)),
    "sys_h_two_walls": seed(surfaces=(("wall", 0.3, 0.2, False), ("wall", -0.4, 0.8, True))),
    "sys_h_dopri5": seed(stepper=1, tol=(1e-8, 1e-8)),
    "sys_h_bulirsch_stoer": seed(stepper=2, tol=(1e-13, 1e-13)),
    "sys_h_tight_tolerance": seed(tol=(1e-15, 1e-15)),
    "sys_h_loose_tolerance": seed(tol=(0.5, 0.5), max_step=1.0),
    "sys_h_budget_1": seed(budget=1),
    "sys_h_after_2_events": seed(after_events=2, max_events=3),
    "sys_h_event_cap_1": seed(max_events=1),
    "sys_h_torques": seed(torques=((0.0, 20.0, -5.0), (0.5, -10.0, 3.0), (1.0, 0.0, 0.0))),
    "sys_h_fast": seed(initial=(0.0, 1.0, 40.0, -40.0), surfaces=()),
    "sys_h_zero_gravity": seed(gravity=0.0, initial=(0.0, 0.5, 1.0, 1.0)),
    "sys_h_heavy_gravity": seed(gravity=30.0, lock=False, surfaces=()),
    "sys_h_inverted": seed(initial=(math.pi, 0.0, 0.0, 0.0), surfaces=()),
    "sys_h_hyperextended_free": seed(lock=False, initial=(0.0, -0.4, 0.0, 0.0), surfaces=()),
    "sys_h_inside_wall": seed(surfaces=(("wall", 0.05, 0.0, False),), initial=(0.5, 0.0, 0.0, 0.0)),
    "dantchev_free": seed(**DANTCHEV, initial=(math.pi / 20, 0.0, 0.1, 0.0), lock=False,
                          surfaces=(), duration=3.0, gravity=9.8),
    "dantchev_locked_wall": seed(**DANTCHEV),
    "point_shank_mass_at_knee": seed(shank=(0.5, [(2.0, 0.0)], [])),
    "massless_thigh": seed(thigh=(0.6, [], [])),
    "nan_length": seed(thigh=("nan", [(4.0, 0.2)], [])),
    "huge_mass": seed(thigh=(0.6, [("huge", 0.2)], [])),
    "tiny_interval": seed(interval=1e-3, duration=3.0),
    "negative_duration": seed(duration=-0.05),
}


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__),
                                                             "corpus", "simulate")
    os.makedirs(out, exist_ok=True)
    for name, data in SEEDS.items():
        with open(os.path.join(out, name), "wb") as f:
            f.write(data)
    open(os.path.join(out, "empty"), "wb").close()


if __name__ == "__main__":
    main()
