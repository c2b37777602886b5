"""Type stubs of the compiled extension (src/*.rs)."""

from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

NUMERICS_VERSION: str
RESULTS_FORMAT: str
RESULTS_VERSION: int

class Polynomial:
    """An exact polynomial: ``coefficients`` and its text (``str()``)."""

    @property
    def variables(self) -> List[str]:
        """``["t"]`` (Alexander, Jones) or ``["v", "z"]`` (HOMFLY-PT)."""
    @property
    def coefficients(self) -> Dict[Any, int]:
        """``{power: coefficient}``, or ``{(v power, z power): coefficient}`` for HOMFLY-PT."""
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...

class Portion:
    """The knotted portion of an open curve: points ``start..=end``."""

    @property
    def start(self) -> int: ...
    @property
    def end(self) -> int: ...
    @property
    def length(self) -> float:
        """Arc length of the portion."""
    @property
    def start_arclength(self) -> float: ...
    @property
    def end_arclength(self) -> float: ...
    @property
    def points(self) -> int:
        """``end - start + 1``."""

class Knot:
    """What identification found for one curve."""

    @property
    def name(self) -> str:
        """``0_1`` (unknot), ``3_1``, ``+5_2``, ``3_1#-4_1``, ``unknown``."""
    @property
    def candidates(self) -> List[str]:
        """Every name consistent with the invariants (ties), simplest first."""
    @property
    def chirality(self) -> Optional[int]:
        """+1 / −1 chiral with handedness determined, 0 amphichiral, None unknown."""
    @property
    def factors(self) -> List[str]: ...
    @property
    def crossings(self) -> Optional[int]:
        """Crossing number of the named knot (0 unknot, None unknown)."""
    @property
    def diagram_crossings(self) -> int: ...
    @property
    def alexander(self) -> Polynomial: ...
    @property
    def jones(self) -> Polynomial: ...
    @property
    def homfly(self) -> Optional[Polynomial]: ...
    @property
    def signature(self) -> int: ...
    @property
    def portion(self) -> Optional[Portion]: ...
    @property
    def agreement(self) -> Optional[float]: ...
    @property
    def limited(self) -> Optional[str]:
        """Why the per-chain budget (10 s, 1024 MB) cut the analysis short, what it skipped
        and the exact |Δ(−1)|; None for a complete analysis."""
    @property
    def is_knotted(self) -> bool: ...

class Checkpoint:
    """The integrator's full state (picklable)."""

    @property
    def step(self) -> int: ...
    @property
    def points(self) -> int: ...
    def to_json(self) -> str: ...
    @staticmethod
    def from_json(text: str) -> "Checkpoint": ...

class Run:
    """Samples of one ``Simulation.run``."""

    @property
    def times(self) -> npt.NDArray[np.float64]: ...
    @property
    def positions(self) -> npt.NDArray[np.float64]:
        """``(S, N, 3)``."""
    @property
    def knots(self) -> Optional[List[str]]: ...
    @property
    def start(self) -> npt.NDArray[np.int64]: ...
    @property
    def end(self) -> npt.NDArray[np.int64]: ...
    @property
    def length(self) -> npt.NDArray[np.float64]: ...
    @property
    def diagnostics(self) -> Dict[str, npt.NDArray[Any]]: ...
    @property
    def status(self) -> str:
        """``completed``, ``recovered`` or ``failed``."""
    @property
    def error(self) -> Optional[str]: ...
    def __len__(self) -> int: ...

class Simulation:
    """One realization of a fiber in a flow (scene keys as in ``runner simulate``)."""

    def __init__(self, **scene: Any) -> None: ...
    def run(
        self,
        duration: Optional[float] = None,
        samples_per_time: Optional[float] = None,
        knots: bool = True,
        closure: str = "minimally_interfering",
        locate: bool = True,
    ) -> Run: ...
    @property
    def state(self) -> Dict[str, Any]:
        """time, dt, positions, velocities, arclength, diagnostics, worst_diagnostics,
        recoveries."""
    @property
    def time(self) -> float: ...
    @property
    def scene(self) -> Dict[str, Any]: ...
    def checkpoint(self) -> Checkpoint: ...
    def restore(self, checkpoint: Checkpoint) -> None: ...

class Flow:
    """A background flow (the ``flow`` scene key)."""

    def __init__(self, spec: Union[str, int, Mapping[str, Any]]) -> None: ...
    def velocity(self, points: npt.ArrayLike, t: float = 0.0) -> npt.NDArray[np.float64]: ...
    def gradient(self, points: npt.ArrayLike, t: float = 0.0) -> npt.NDArray[np.float64]: ...
    def ftle(self, horizon: float = 10.0, tracers: int = 256, seed: int = 1) -> Dict[str, Any]: ...
    @property
    def spec(self) -> Any: ...

def table_i() -> Dict[str, Dict[str, Any]]: ...
def analyze(
    curves: Sequence[npt.NDArray[np.float64]],
    name: str,
    single: bool,
    closed: bool,
    closure_name: str,
    locate: bool,
    homfly_budget: Optional[int],
    raise_errors: bool,
) -> List[Optional[Knot]]: ...
def read_results(path: str) -> Dict[str, Any]: ...
def probability(realizations: Sequence[npt.NDArray[np.bool_]]) -> Dict[str, Any]: ...
