# %% [markdown]
# # limbmatch from Python: Sys H's swing and its sensitivity to the masses
#
# A notebook in plain Python (`# %%` cells: VS Code, Jupyter's jupytext, Spyder
# run them one by one), and a script: `python3 docs/python_example.py --out DIR`
# writes the two figures to DIR (default: a temporary directory). Needs the
# module built (README "Python") and matplotlib.

# %%
import argparse
import copy
import json
import pathlib
import tempfile
import time

import matplotlib

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import limbmatch  # noqa: E402

parser = argparse.ArgumentParser(description=__doc__)
parser.add_argument("--out", default=None, help="where to write the figures")
parser.add_argument("--limbs", type=int, default=1000, help="limbs in the sensitivity study")
args, _ = parser.parse_known_args()
out = pathlib.Path(args.out or tempfile.mkdtemp(prefix="limbmatch_example_"))
out.mkdir(parents=True, exist_ok=True)

root = pathlib.Path(__file__).resolve().parents[1]
doc = json.loads((root / "problems" / "sys_h_swing.json").read_text())
limb, scenario = doc["limb"], doc["scenario"]

# %% [markdown]
# ## The limb: coefficients and normal modes

# %%
coefficients = limbmatch.coefficients(limb)
print("coefficients:", {k: round(v, 4) for k, v in coefficients.items()})
for mode in limbmatch.modes(limb)["modes"]:
    print(f"mode: omega {mode['omega']:.3f} rad/s, period {mode['period']:.3f} s")

# %% [markdown]
# ## One swing: toe-off until the knee locks and the foot meets the wall

# %%
swing = limbmatch.simulate(limb, scenario)
s = swing.samples
print(swing, swing.status, f"ended at {swing.end_time:.3f} s")
fig, ax = plt.subplots(figsize=(7, 4))
ax.plot(s["t"], np.degrees(s["hip"]), label="hip flexion")
ax.plot(s["t"], np.degrees(s["knee"]), label="knee flexion")
for event in swing.events:
    ax.axvline(event["t"], color="grey", lw=0.8, ls=":")
    ax.annotate(event["kind"], (event["t"], ax.get_ylim()[1]), rotation=90, va="top",
                fontsize=7, color="grey")
ax.set_xlabel("t [s]")
ax.set_ylabel("angle [deg]")
ax.set_title("Sys H swing (body path)")
ax.legend()
fig.tight_layout()
fig.savefig(out / "swing.png", dpi=100)
print("wrote", out / "swing.png")

# %% [markdown]
# ## Sensitivity: 1,000 limbs with every mass perturbed by up to ±10 %
#
# simulate_many runs them in parallel with the GIL released; each result is
# the one simulate() would give for its limb, whatever the thread count.

# %%
rng = np.random.default_rng(2021)
limbs, scale = [], []
for _ in range(args.limbs):
    perturbed = copy.deepcopy(limb)
    factors = 1 + 0.1 * rng.uniform(-1, 1, size=4)
    masses = perturbed["thigh"]["masses"] + perturbed["shank"]["masses"]
    for m, f in zip(masses, factors):
        m["mass"] *= f
    limbs.append(perturbed)
    scale.append(factors)
scale = np.array(scale)

start = time.perf_counter()
runs = limbmatch.simulate_many(limbs, scenario, threads=0)
seconds = time.perf_counter() - start
print(f"{len(runs)} swings in {seconds * 1e3:.0f} ms ({len(runs) / seconds:,.0f} swings/s)")


def lock_time(run):
    """When the knee first locks [s] (nan if it never does)."""
    return next((e["t"] for e in run.events if e["kind"] == "knee_lock"), np.nan)


locks = np.array([lock_time(r) for r in runs])
nominal = lock_time(swing)
print(f"knee lock at {nominal:.4f} s nominal; perturbed {np.nanmin(locks):.4f}"
      f"..{np.nanmax(locks):.4f} s")
# Linear sensitivity of the lock time to each mass factor (least squares).
design = np.column_stack([np.ones(len(runs)), scale - 1])
ok = np.isfinite(locks)
slopes = np.linalg.lstsq(design[ok], locks[ok], rcond=None)[0][1:]
for name, slope in zip(["m1a", "m1b", "m2a", "m2b"], slopes):
    print(f"d(lock time)/d(relative {name}) = {slope * 1e3:+.2f} ms per 100 %")

fig, ax = plt.subplots(figsize=(7, 4))
ax.hist(locks[ok], bins=40)
ax.axvline(nominal, color="k", ls="--", label="nominal Sys H")
ax.set_xlabel("knee lock time [s]")
ax.set_ylabel("limbs")
ax.set_title(f"{ok.sum()} perturbed limbs (masses ±10 %)")
ax.legend()
fig.tight_layout()
fig.savefig(out / "sensitivity.png", dpi=100)
print("wrote", out / "sensitivity.png")
