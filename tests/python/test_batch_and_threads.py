"""simulate_many against simulate one by one and across thread counts; the
GIL released during long calls; Ctrl-C and progress callbacks."""

import _thread
import copy
import gc
import os
import signal
import threading
import time

import numpy as np
import pytest

import limbmatch
from conftest import problem


def perturbed_limbs(count, seed=7):
    """Sys H with its masses and positions perturbed by up to 5 %."""
    base = problem("sys_h_swing.json")["limb"]
    rng = np.random.default_rng(seed)
    limbs = []
    for _ in range(count):
        limb = copy.deepcopy(base)
        for link in ("thigh", "shank"):
            for m in limb[link]["masses"]:
                m["mass"] *= 1 + 0.05 * rng.uniform(-1, 1)
                m["position"] *= 1 + 0.05 * rng.uniform(-1, 1)
        limbs.append(limb)
    return limbs


def same(a, b):
    return a.to_dict() == b.to_dict() and all(
        np.array_equal(a.samples[k], b.samples[k]) for k in a.samples)


@pytest.mark.parametrize("path", ["bodies", "coefficients"])
def test_batch_equals_one_by_one(path):
    scenario = problem("sys_h_swing.json")["scenario"]
    limbs = perturbed_limbs(24)
    batch = limbmatch.simulate_many(limbs, scenario, threads=2, path=path)
    assert len(batch) == len(limbs)
    for limb, got in zip(limbs, batch):
        assert same(got, limbmatch.simulate(limb, scenario, path=path))


def test_batch_on_one_and_two_threads_identical():
    scenario = problem("sys_h_swing.json")["scenario"]
    limbs = perturbed_limbs(120)
    one = limbmatch.simulate_many(limbs, scenario, threads=1)
    two = limbmatch.simulate_many(limbs, scenario, threads=2)
    assert all(same(a, b) for a, b in zip(one, two))
    assert len({r.events[0]["t"] for r in one}) > 100  # the perturbations changed the swings


def test_batch_with_one_scenario_per_limb():
    doc = problem("sys_h_swing.json")
    scenarios = []
    for hip in (-0.3, -0.35, -0.4):
        sc = copy.deepcopy(doc["scenario"])
        sc["initial"]["hip"] = hip
        scenarios.append(sc)
    batch = limbmatch.simulate_many([doc["limb"]] * 3, scenarios)
    for sc, got in zip(scenarios, batch):
        assert same(got, limbmatch.simulate(doc["limb"], sc))
    assert limbmatch.simulate_many([], doc["scenario"]) == []


def long_swing():
    """Sys H swinging free for 40,000 s: about 800,000 steps, seconds of work."""
    doc = problem("sys_h_swing.json")
    scenario = dict(doc["scenario"], duration=40000.0, sample_interval=10.0, knee_lock=False)
    del scenario["surfaces"]
    return doc["limb"], scenario


def test_gil_released_during_a_long_call():
    limb, scenario = problem("sys_h_swing.json")["limb"], problem("sys_h_swing.json")["scenario"]
    count = 3000
    ticks = []
    stop = threading.Event()

    def ticker():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    thread = threading.Thread(target=ticker)
    thread.start()
    time.sleep(0.01)
    start = time.perf_counter()
    limbmatch.simulate_many([limb] * count, scenario, threads=1)
    end = time.perf_counter()
    stop.set()
    thread.join()
    during = [t for t in ticks if start < t < end]
    # A ticker starved by a held GIL would not tick at all until the call returned.
    assert len(during) >= 10, (len(during), end - start)


def sigint():
    """Ctrl-C in a terminal: SIGINT to the process."""
    os.kill(os.getpid(), signal.SIGINT)


def interrupted_after(seconds, interrupt, call, *args, **kwargs):
    """`interrupt()` `seconds` into the call: returns how long the call took to
    raise KeyboardInterrupt."""
    timer = threading.Timer(seconds, interrupt)
    start = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        call(*args, **kwargs)
    timer.join()
    return time.perf_counter() - start


def test_sigint_cancels_a_swing():
    limb, scenario = long_swing()
    assert interrupted_after(0.2, sigint, limbmatch.simulate, limb, scenario) < 2.0
    # The module stays usable, and Python's handler is back in place.
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    doc = problem("sys_h_swing.json")
    assert limbmatch.simulate(doc["limb"], doc["scenario"]).status == "completed"
    with pytest.raises(KeyboardInterrupt):
        sigint()
        time.sleep(1)


def test_sigint_under_a_handler_that_does_not_raise_stops_the_swing():
    limb, scenario = long_swing()
    scenario["duration"] = 4000.0
    seen = []
    previous = signal.signal(signal.SIGINT, lambda *a: seen.append(a))
    try:
        timer = threading.Timer(0.05, sigint)
        timer.start()
        result = limbmatch.simulate(limb, scenario)
        timer.join()
    finally:
        signal.signal(signal.SIGINT, previous)
    assert seen  # Python's handler ran
    assert result.status == "cancelled"  # and the swing was stopped there


@pytest.mark.parametrize("interrupt", [sigint, _thread.interrupt_main])
def test_keyboard_interrupt_cancels_a_batch(interrupt):
    limb, scenario = long_swing()
    assert interrupted_after(0.2, interrupt, limbmatch.simulate_many, [limb] * 16, scenario,
                             threads=1) < 2.0


def test_sigint_cancels_a_search():
    """A real SIGINT to the process, as Ctrl-C in a terminal sends it."""
    job = problem("sys_h_kinematic.json")
    job["search"]["position_step"] = 0.002  # minutes of search
    job["search"]["max_points"] = 1e18
    started = threading.Event()
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    start = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        limbmatch.search(job, threads=1, progress=lambda phase, f: started.set())
    timer.join()
    assert time.perf_counter() - start < 5.0
    assert started.is_set()


def test_progress_reports_every_phase():
    seen = []
    limbmatch.run(problem("sys_h_kinematic.json"), threads=2,
                  progress=lambda phase, fraction: seen.append((phase, fraction)))
    phases = [p for p, _ in seen]
    assert [p for i, p in enumerate(phases) if p not in phases[:i]] == ["search", "refine",
                                                                        "verify"]
    for phase in ("search", "refine", "verify"):
        fractions = [f for p, f in seen if p == phase]
        assert fractions[0] == 0.0 and fractions[-1] == 1.0
        assert all(0.0 <= f <= 1.0 for f in fractions)


def test_progress_exception_stops_the_run():
    class Stop(Exception):
        pass

    def progress(phase, fraction):
        if phase == "refine":
            raise Stop(phase)

    with pytest.raises(Stop):
        limbmatch.run(problem("sys_h_kinematic.json"), threads=2, progress=progress)


def test_batch_of_swings_larger_than_a_store_block():
    """60,001 samples a swing (9 MB, more than the store's 8 MiB blocks)."""
    limb, scenario = long_swing()
    scenario.update(duration=600.0, sample_interval=0.01)
    limbs = perturbed_limbs(3)
    batch = limbmatch.simulate_many(limbs, scenario, threads=2)
    for limb, got in zip(limbs, batch):
        assert len(got) == 60001
        one = limbmatch.simulate(limb, scenario)
        assert all(np.array_equal(got.samples[k], one.samples[k]) for k in one.samples)
    last = limbmatch.simulate_many(limbs, scenario, threads=2)[2]
    gc.collect()  # the other two results are gone; the store stays with this one
    assert last.to_dict()["samples"][-1]["t"] == 600.0
    assert len(last) == 60001

