"""limbmatch for Python: a limb's coefficients and modes, its swing, and design jobs.

Every input is the dict a limbmatch JSON file would hold (a limb, a scenario,
a design job); it is checked by the same code as the command line's, and bad
input raises InputError naming each problem by JSON path. Every document
returned is the one the command line prints, as a dict.

    import json, limbmatch
    doc = json.load(open("problems/sys_h_swing.json"))
    swing = limbmatch.simulate(doc["limb"], doc["scenario"])
    swing.samples["knee"]          # numpy array
    limbmatch.simulate_many([doc["limb"]] * 1000, doc["scenario"], threads=2)
"""

import os as _os

# The Ipopt backend, when installed beside the extension (cmake --install,
# pip): the library loads it from $LIMBMATCH_IPOPT_MODULE on first use.
_ipopt = _os.path.join(_os.path.dirname(__file__), "limbmatch_ipopt.so")
if _os.path.exists(_ipopt) and not _os.environ.get("LIMBMATCH_IPOPT_MODULE"):
    _os.environ["LIMBMATCH_IPOPT_MODULE"] = _ipopt

from ._limbmatch import (  # noqa: E402
    InputError,
    SimulationResult,
    __version__,
    coefficients,
    modes,
    run,
    search,
    simulate,
    simulate_many,
    validate,
)

__all__ = [
    "InputError",
    "SimulationResult",
    "__version__",
    "coefficients",
    "modes",
    "run",
    "search",
    "simulate",
    "simulate_many",
    "validate",
]
