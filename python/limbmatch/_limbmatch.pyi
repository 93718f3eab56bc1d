"""Type hints for limbmatch's compiled module (python/bindings/module.cpp)."""

import os
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

Document = Dict[str, Any]
Progress = Callable[[str, float], Any]

class InputError(ValueError):
    """Bad input: every problem with the JSON path of its field."""

    source: str
    problems: List[Tuple[str, str]]

class SimulationResult:
    """One simulated swing."""

    @property
    def status(self) -> str:
        """How the swing ended: completed, first_contact, ..., step_budget or cancelled."""
    @property
    def message(self) -> str:
        """Why it ended, in words."""
    @property
    def path(self) -> str:
        """The dynamics path: bodies or coefficients."""
    @property
    def end_time(self) -> float:
        """Where the simulation stopped [s]."""
    @property
    def steps(self) -> int:
        """Accepted integration steps."""
    @property
    def rhs_evaluations(self) -> int:
        """Right-hand-side evaluations."""
    @property
    def scenario(self) -> Document:
        """The scenario as run, every default filled in."""
    @property
    def samples(self) -> Dict[str, npt.NDArray[Any]]:
        """Read-only arrays keyed as the JSON samples: (n,) numbers, (n, 2) vectors, locked bool."""
    @property
    def events(self) -> List[Document]:
        """The events as dicts, as in the JSON document."""
    def to_dict(self) -> Document:
        """The document `limbmatch simulate` prints."""
    def to_pandas(self) -> Any:
        """The samples as a pandas.DataFrame with the CSV's columns."""
    def __len__(self) -> int:
        """The number of samples."""

def coefficients(limb: Mapping[str, Any]) -> Document:
    """A limb's coefficients {a, b, d, e, f, h, k, s}, as `limbmatch coeffs`."""

def modes(limb: Mapping[str, Any], gravity: float = 9.81) -> Document:
    """The limb's small-oscillation normal modes, as `limbmatch modes`."""

def simulate(
    limb: Mapping[str, Any], scenario: Mapping[str, Any], path: str = "bodies"
) -> SimulationResult:
    """One hybrid swing, as `limbmatch simulate` of {"limb": limb, "scenario": scenario}."""

def simulate_many(
    limbs: Sequence[Mapping[str, Any]],
    scenarios: Union[Mapping[str, Any], Sequence[Mapping[str, Any]]],
    threads: int = 0,
    path: str = "bodies",
) -> List[SimulationResult]:
    """A batch of swings in parallel (GIL released), each identical to simulate()."""

def search(
    job: Mapping[str, Any],
    threads: Optional[int] = None,
    force: bool = False,
    progress: Optional[Progress] = None,
) -> Document:
    """A design job's search and refinement, as `limbmatch search`: its summary."""

def run(
    job: Mapping[str, Any],
    out: Union[None, str, "os.PathLike[str]"] = None,
    threads: Optional[int] = None,
    force: bool = False,
    progress: Optional[Progress] = None,
) -> Document:
    """A design job end to end, as `limbmatch run`: the results.json document."""

def validate(job: Mapping[str, Any]) -> Document:
    """A design job's check and grid size, as `limbmatch validate`."""
