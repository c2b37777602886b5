"""knotflow: knot identification and localisation on numpy curves, and the knotflow fiber engine.

Curves are ``(N, 3)`` float arrays; a batch is a list of such arrays (of any lengths) or an
``(M, N, 3)`` array. Curves are open unless ``closed=True``; an open curve is closed first with
``closure`` (the manifests' names: ``minimally_interfering`` (default), ``direct``, ``outside``,
``stochastic``). Batches are analysed on all cores with the GIL released (set
``RAYON_NUM_THREADS`` to use fewer).

Knots (names as in the results files: ``0_1`` is the unknot, ``+3_1``, ``3_1#-4_1``,
``unknown``):

- :func:`identify` -> :class:`Knot` (name, crossings, chirality, factors, polynomials, ties);
- :func:`locate` / :func:`knot_core` -> :class:`Portion` (start, end, length), as
  ``runner knots --locate`` gives it;
- :func:`alexander`, :func:`jones`, :func:`homfly` -> :class:`Polynomial`.

For Topoly users (``import topoly``):

================================================  ===============================================
Topoly                                            knotflow
================================================  ===============================================
``alexander(curve, closure=..., tries=...)``      ``identify(curve).name``; ``alexander(curve)``
  (the knot type, by the Alexander polynomial)      gives the polynomial itself
``jones(curve)``, ``homfly(curve)``               ``jones(curve)``, ``homfly(curve)``
  (knot type from that invariant)                   (the polynomial; ``identify`` names the knot
                                                    from Alexander, Jones, signature and, for
                                                    ties, HOMFLY-PT together)
``find_spots(alexander(curve, matrix=True))``,    ``locate(curve)`` / ``knot_core(curve)``: the
  KymoKnot's knot core                              shortest knotted portion (top-down search)
``closure=Closure.CLOSED``                        ``closed=True``
``closure=Closure.TWO_POINTS`` / ``ONE_POINT`` /  ``closure="stochastic"`` (25 seeded closures,
  ``RAYS``, ``tries=200`` (random closures)         majority name, ``Knot.agreement``)
``closure=Closure.MASS_CENTER``                   ``closure="outside"`` (out from each end,
                                                    joined far away); ``"direct"`` joins the
                                                    ends; default ``"minimally_interfering"``
``chiral=True``                                   always: ``Knot.chirality``, signed names
================================================  ===============================================

The engine: :class:`Simulation` (scene keys as in ``runner simulate``'s YAML), :class:`Flow`
(velocities, gradients, FTLE), :func:`table_i`. Results files: :mod:`knotflow.results`,
statistics: :mod:`knotflow.stats`.
"""

from __future__ import annotations

from typing import Any, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _core
from ._core import (
    NUMERICS_VERSION,
    Checkpoint,
    Flow,
    Knot,
    Polynomial,
    Portion,
    Run,
    Simulation,
    table_i,
)

__all__ = [
    "NUMERICS_VERSION",
    "Checkpoint",
    "Flow",
    "Knot",
    "Polynomial",
    "Portion",
    "Run",
    "Simulation",
    "alexander",
    "homfly",
    "identify",
    "jones",
    "knot_core",
    "locate",
    "table_i",
]

#: The HOMFLY-PT skein recursion's default work budget (the engine's, for ties).
HOMFLY_BUDGET = 20_000

CurveLike = Any


def _as_array(value: Any, name: str) -> np.ndarray:
    try:
        return np.ascontiguousarray(value, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise TypeError(
            f"{name}: expected an (N, 3) array of real numbers, got {type(value).__name__} ({e})"
        ) from None


def _one_curve(value: Any, name: str) -> np.ndarray:
    if np.iscomplexobj(value):
        raise TypeError(f"{name}: expected real coordinates, got a complex array")
    a = _as_array(value, name)
    if a.ndim != 2 or a.shape[1] != 3:
        raise ValueError(f"{name}: expected an (N, 3) array of points, got shape {a.shape}")
    return a


def _curves(value: Any, name: str, batch: str) -> Tuple[List[np.ndarray], bool]:
    """The curves of ``value`` as (N, 3) float64 arrays, and whether it was a single curve;
    errors call it ``name``, or ``batch[i]`` for one curve of a batch."""
    if isinstance(value, (str, bytes, dict)) or value is None:
        raise TypeError(
            f"{name}: expected an (N, 3) array, an (M, N, 3) array or a list of (N, 3) arrays, "
            f"got {type(value).__name__}"
        )
    if isinstance(value, (list, tuple)):
        if len(value) == 0:
            return [], False
        try:
            a = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError):
            # Ragged: a list of curves of different lengths; otherwise not numbers at all.
            if all(np.ndim(c) == 2 for c in value):
                return [_one_curve(c, f"{batch}[{i}]") for i, c in enumerate(value)], False
            _as_array(value, name)
            raise
        if a.ndim == 2:
            return [_one_curve(a, name)], True
        if a.ndim == 3:
            return [_one_curve(c, f"{batch}[{i}]") for i, c in enumerate(a)], False
        raise ValueError(f"{name}: expected (N, 3) or (M, N, 3) coordinates, got shape {a.shape}")
    if np.iscomplexobj(value):
        raise TypeError(f"{name}: expected real coordinates, got a complex array")
    a = _as_array(value, name)
    if a.ndim == 2:
        return [_one_curve(a, name)], True
    if a.ndim == 3:
        return [np.ascontiguousarray(c) for c in a], False
    raise ValueError(f"{name}: expected an (N, 3) or (M, N, 3) array, got shape {a.shape}")


def _analyze(
    curves: CurveLike,
    *,
    closed: bool,
    closure: str,
    locate: bool,
    homfly_budget: Optional[int],
    on_error: str,
) -> Tuple[List[Optional[Knot]], bool]:
    if not isinstance(closed, (bool, np.bool_)):
        raise TypeError(f"closed: expected True or False, got {closed!r}")
    if not isinstance(closure, str):
        raise TypeError(f"closure: expected a closure name, got {closure!r}")
    if on_error not in ("raise", "none"):
        raise ValueError(f"on_error: expected 'raise' or 'none', got {on_error!r}")
    items, single = _curves(curves, "curve", "curves")
    label = "curve" if single else "curves"
    knots = _core.analyze(
        items, label, single, bool(closed), closure, locate, homfly_budget, on_error == "raise"
    )
    return knots, single


def identify(
    curves: CurveLike,
    *,
    closed: bool = False,
    closure: str = "minimally_interfering",
    locate: bool = False,
    homfly: bool = False,
    on_error: str = "raise",
) -> Union[Knot, List[Optional[Knot]]]:
    """Identify the knot of a curve, or of every curve of a batch.

    Parameters
    ----------
    curves : (N, 3) array, (M, N, 3) array or list of (N, 3) arrays
        One curve returns one :class:`Knot`; a batch returns a list, computed in parallel.
    closed : bool
        The curve is a ring (its last point joins its first); default open.
    closure : str
        How an open curve is closed: ``minimally_interfering`` (default), ``direct``,
        ``outside`` or ``stochastic``.
    locate : bool
        Also find the knotted portion (``Knot.portion``), open curves only.
    homfly : bool
        Always compute HOMFLY-PT (``Knot.homfly``); otherwise it is only computed to break ties.
    on_error : ``"raise"`` or ``"none"``
        A curve that cannot be analysed (NaN, repeated consecutive points, fewer than 4 points)
        raises ``ValueError`` naming it, or gives ``None`` in a batch.

    Returns
    -------
    Knot or list of Knot
        ``name`` (``0_1``, ``+3_1``, ``3_1#-4_1``, ``unknown``), ``crossings``, ``chirality``,
        ``factors``, ``alexander``, ``jones``, ``homfly``, ``signature``, ``candidates`` (ties),
        ``portion``, ``diagram_crossings``.

    Topoly: ``topoly.alexander(curve)`` (knot type); knotflow also uses Jones, the signature
    and HOMFLY-PT, so chirality and ties between Alexander-equal knots are resolved.
    """
    knots, single = _analyze(
        curves,
        closed=closed,
        closure=closure,
        locate=locate,
        homfly_budget=HOMFLY_BUDGET if homfly else None,
        on_error=on_error,
    )
    return knots[0] if single else knots


def locate(
    curves: CurveLike,
    *,
    closure: str = "minimally_interfering",
    on_error: str = "raise",
) -> Union[Optional[Portion], List[Optional[Portion]]]:
    """The knotted portion of an open curve (or of each curve of a batch), or None if unknotted.

    The same search as ``runner knots --locate``: the chain is shortened from each end by
    bisection while the closed sub-chain keeps the knot's determinant and Alexander polynomial
    (and Jones polynomial where Alexander is trivial). Returns a :class:`Portion`: ``start``,
    ``end`` (0-based point indices, inclusive), ``length`` (arc length), ``start_arclength``,
    ``end_arclength`` (arc length from point 0).

    Topoly: the knot core that ``find_spots`` reads off ``alexander(..., matrix=True)``;
    KymoKnot's ``KymoKnot_linear`` top-down search.
    """
    knots, single = _analyze(
        curves, closed=False, closure=closure, locate=True, homfly_budget=None, on_error=on_error
    )
    portions = [k.portion if k is not None else None for k in knots]
    return portions[0] if single else portions


knot_core = locate
knot_core.__doc__ = locate.__doc__


def _polynomial(which: str):
    def poly(
        curves: CurveLike,
        *,
        closed: bool = False,
        closure: str = "minimally_interfering",
        on_error: str = "raise",
    ) -> Union[Polynomial, List[Optional[Polynomial]]]:
        knots, single = _analyze(
            curves,
            closed=closed,
            closure=closure,
            locate=False,
            homfly_budget=None,
            on_error=on_error,
        )
        out = [getattr(k, which) if k is not None else None for k in knots]
        return out[0] if single else out

    return poly


alexander = _polynomial("alexander")
alexander.__name__ = "alexander"
alexander.__doc__ = """The Alexander polynomial of a curve (or of each curve of a batch).

Normalised: lowest power 0, first coefficient positive; ``Polynomial.coefficients`` is
``{power: coefficient}``, ``str()`` the text (``1 - t + t^2`` for the trefoil).
Topoly's ``alexander(curve)`` returns the knot type instead: use ``identify(curve).name``.
"""

jones = _polynomial("jones")
jones.__name__ = "jones"
jones.__doc__ = """The Jones polynomial of a curve (or of each curve of a batch).

``Polynomial.coefficients`` is ``{power of t: coefficient}``; it changes t -> 1/t under
mirroring, so it tells a knot from its mirror image. Topoly's ``jones(curve)`` returns the
knot type: use ``identify(curve).name``.
"""


def homfly(
    curves: CurveLike,
    *,
    closed: bool = False,
    closure: str = "minimally_interfering",
    budget: int = HOMFLY_BUDGET,
    on_error: str = "raise",
) -> Union[Optional[Polynomial], List[Optional[Polynomial]]]:
    """The HOMFLY-PT polynomial of a curve (or of each curve of a batch), KnotInfo's convention.

    ``v^-1 P(L+) - v P(L-) = z P(L0)``; ``Polynomial.coefficients`` is
    ``{(power of v, power of z): coefficient}``. The skein recursion is exponential in the worst
    case: past ``budget`` recursion steps the result is None. Topoly's ``homfly(curve)``
    returns the knot type: use ``identify(curve).name``.
    """
    if not isinstance(budget, (int, np.integer)) or isinstance(budget, bool) or budget < 1:
        raise ValueError(f"budget: expected a positive integer, got {budget!r}")
    knots, single = _analyze(
        curves,
        closed=closed,
        closure=closure,
        locate=False,
        homfly_budget=int(budget),
        on_error=on_error,
    )
    out = [k.homfly if k is not None else None for k in knots]
    return out[0] if single else out


from . import results, stats  # noqa: E402  (submodules: knotflow.results.load, knotflow.stats)
