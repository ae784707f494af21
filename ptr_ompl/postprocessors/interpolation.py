"""The interpolating post-processors of :mod:`ptr_ompl.algorithms` for ``og.PathGeometric``.

* :class:`MidpointInterpolation`: post triangular processing of midpoint
  interpolation (Kang, Lim & Jung 2021).
* :class:`BidirectionalInterpolation`: its forward and backward passes (Jung
  et al. 2021).
* :class:`VertexPulling`: optimal shortcuts, then vertices pulled toward the
  corners they bend around; the strongest of them (see
  ``python -m studies.interpolation_study``).

They work through ``si`` alone: segments are tested with ``si.checkMotion``
in the path's direction (and every state they make with ``si.isValid``: a
motion validator need not test a motion's end states,
:meth:`~ptr_ompl.adapters.core.CheckingCore.motion_test`), new states are made by the state space's own
``interpolate`` into ``si.allocState()`` states and lengths come from
``si.distance``. The midpoint methods work in any space with a motion
validator: where the space says its interpolation is not symmetric or its
distance not a metric (``DubinsStateSpace``), they interpolate in the path's
direction and compare every replacement's length before making it.
:class:`VertexPulling` tests every new segment in the path's direction (its
backward sweeps through the reversed geometry) and takes a candidate path
only where ``si.distance`` along it says it is shorter, so it needs neither
symmetry nor the triangle inequality either. When
``si`` comes from :meth:`PolygonMap.simple_setup` the same algorithms run on
the path's coordinates with linear interpolation and the map's exact tests
(one GEOS predicate per segment, batched where the algorithm allows).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray
from ompl import base as ob

from ..adapters import CheckingCore
from ..algorithms.midpoint import (
    DEFAULT_MAX_PASSES,
    DEFAULT_MIDPOINT_FRACTION,
    DEFAULT_MIDPOINT_TOLERANCE,
    bidirectional_interpolation,
    midpoint_interpolation,
)
from ..algorithms.options import check_fraction, check_int, check_positive, check_tolerance
from ..algorithms.primitives import euclidean_distance_many, linear_interpolate_many
from ..algorithms.subsequence import DEFAULT_MAX_PAIRS, DEFAULT_WINDOW
from ..algorithms.vertex_pulling import (
    DEFAULT_DENSE_PAIRS,
    DEFAULT_DENSE_POINTS,
    DEFAULT_MAX_SWEEPS,
    DEFAULT_PULL_FRACTION,
    DEFAULT_TOLERANCE,
    pull_vertices,
)
from .base import PathPostProcessor, register_post_processor

__all__ = ["MidpointInterpolation", "BidirectionalInterpolation", "VertexPulling"]


def _space_interpolate(si):
    """``interpolate(a, b, t)`` into a new ``si.allocState()`` (Python owns it: never freed by hand)."""
    space = si.getStateSpace()

    def interpolate(a, b, t):
        out = si.allocState()
        space.interpolate(a, b, float(t), out)
        return out

    return interpolate


def _planar_callables(world, clearance):
    """Scalar and batched segment tests, interpolation and distance on a polygon map's (x, y) tuples."""
    motion_free = world.motion_free
    # The path was validated finite and interpolation keeps it so: the map's unchecked batch
    # test (one GEOS call per batch) is safe, as in CheckingCore.connect_many.
    batch_free = world.finite_segments_free

    def can_connect(a, b):
        return motion_free(a[0], a[1], b[0], b[1], clearance)

    def connect_many(points, pairs):
        return batch_free(np.asarray(points, dtype=float)[np.asarray(pairs, dtype=np.intp)], clearance).tolist()

    def interpolate(a, b, t):
        return (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))

    def distance(a, b):
        return math.hypot(b[0] - a[0], b[1] - a[1])

    return {"can_connect": can_connect, "interpolate": interpolate, "distance": distance,
            "connect_many": connect_many, "interpolate_many": linear_interpolate_many,
            "distance_many": euclidean_distance_many}


def _planar_points(xy):
    return [tuple(p) for p in xy.tolist()]


class _MidpointFamily(PathPostProcessor):
    """Shared options and plumbing of the two midpoint-interpolation post-processors."""

    _algorithm: Callable[..., list[Any]] | None = None
    budgets = ("max_checks", "max_time")

    def __init__(self, si: ob.SpaceInformation, *, clearance: float = 0.0, check_input: bool = True,
                 resolution: float | None = None, fraction: float = DEFAULT_MIDPOINT_FRACTION,
                 tolerance: float = DEFAULT_MIDPOINT_TOLERANCE, max_passes: int = DEFAULT_MAX_PASSES,
                 max_checks: int | None = None, max_time: float | None = None) -> None:
        super().__init__(si, clearance=clearance, check_input=check_input)
        self.resolution = check_positive(resolution, "resolution", allow_none=True)
        self.fraction = check_fraction(fraction, "fraction")
        self.tolerance = check_tolerance(tolerance)
        self.max_passes = check_int(max_passes, "max_passes", 1)
        self.max_checks, self.max_time = self._set_budgets(max_checks, max_time)

    def _options(self, core):
        return {"resolution": self.resolution, "fraction": self.fraction, "tolerance": self.tolerance,
                "max_passes": self.max_passes, "stats": core.stats, "budget": core.budget}

    def _run_algorithm(self, *args, **kwargs):
        algorithm = type(self)._algorithm
        assert algorithm is not None, "a midpoint post-processor sets _algorithm"
        return algorithm(*args, **kwargs)

    def shorten_points(self, core: CheckingCore, xy: NDArray[np.float64]) -> NDArray[np.float64]:
        planar = _planar_callables(core.world, core.segment_clearance)
        result = self._run_algorithm(_planar_points(xy), planar["can_connect"], planar["interpolate"],
                                     planar["distance"], **self._options(core))
        return np.array(result, dtype=float).reshape(-1, 2)

    def shorten_states(self, core: CheckingCore, states: list) -> list:
        si, traits = core.si, core.traits
        return self._run_algorithm(list(states), core.motion_test(), _space_interpolate(si), si.distance,
                                   symmetric=traits.symmetric_interpolate, metric=traits.metric,
                                   **self._options(core))


class MidpointInterpolation(_MidpointFamily):
    """Post triangular processing of midpoint interpolation (Kang, Lim & Jung, Appl. Sci. 11(18):8483, 2021).

    PTR's pass, except that where the shortcut from a waypoint to the one two
    ahead is blocked, the parent in between is replaced by two points on its
    legs: the legs' midpoints if the segment between them is free, else the
    points 1/4, 1/8, ... of the legs away from the parent. Passes repeat until
    one changes nothing. See :func:`ptr_ompl.algorithms.midpoint.midpoint_interpolation`.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
        Any space with a motion validator (a Dubins car's too); a ``PolygonMap`` space is
        processed exactly on its coordinates.
    clearance : float, keyword-only
        As for :class:`~ptr_ompl.PostTriangularRewiring` (polygon maps only).
    check_input : bool, keyword-only
        Validate the input path first (default True).
    resolution : float or None, keyword-only
        Stop halving once the interpolation points are closer than this to
        the parent, in the space's distance units. None (default): after
        ``fraction`` of the longer leg.
    fraction : float, keyword-only
        Smallest share of a leg tried when ``resolution`` is None (default
        1/64).
    tolerance : float, keyword-only
        A pass gaining less than this share of the length counts as changing
        nothing (default 1e-4; 0: stop only when nothing changes, the paper's
        rule, which never happens where a clearance rounds the corners).
    max_passes : int, keyword-only
        Safety cap on the number of passes (default 100).
    max_checks : int or None, keyword-only
        Budget of segment tests (``si.checkMotion`` calls; on a polygon map
        exact segment tests), never exceeded; the input's validation is not
        part of it (``last_stats.input_checks``). When it runs out the pass
        in progress stops where it is and the path so far, whose every
        change was tested, is the result. Default None: no limit.
    max_time : float or None, keyword-only
        The same, in seconds on a monotonic clock (default None).

    Attributes
    ----------
    last_stats : Stats
        After a call: passes, motion checks, states removed and inserted;
        ``stopped`` is ``"max_checks"`` or ``"max_time"`` if a budget ran out.
    """

    name = "MidpointInterpolation"
    _algorithm = staticmethod(midpoint_interpolation)


class BidirectionalInterpolation(_MidpointFamily):
    """Bidirectional interpolation (Jung et al., Sensors 21(21):7425, 2021): midpoint passes both ways.

    Alternates :class:`MidpointInterpolation`'s pass from start to goal with
    the same pass from goal to start until neither changes the path (see
    :func:`ptr_ompl.algorithms.midpoint.bidirectional_interpolation`). Parameters
    as for :class:`MidpointInterpolation` (budgets included); ``max_passes``
    counts each direction as one pass.
    """

    name = "BidirectionalInterpolation"
    _algorithm = staticmethod(bidirectional_interpolation)


class VertexPulling(PathPostProcessor):
    """Optimal shortcuts, then every vertex pulled onto the corner it bends around, in place.

    The strongest of ptr_ompl's general post-processors (measured by
    ``python -m studies.interpolation_study``). It shortcuts over the
    input's waypoints optimally (dynamic programming over the free jumps of
    up to ``window`` waypoints, which PTR takes greedily), replaces every
    vertex by its widest free chord and shortcuts again over all pairs (which
    finds straight segments past obstacles, into a shorter homotopy class),
    tries the best free long jumps between points cut densely along the
    input (tested in one batch; skipped where a straight-line bound prunes
    little, as in a maze), then sweeps the path alternately forward and backward, sliding each
    vertex along its leg until its view is blocked (onto the obstacle corner)
    or splitting it where it bends around two corners. Every new segment is
    tested and no step lengthens the path; the result converges toward the
    shortest path of its homotopy class. See
    :func:`ptr_ompl.algorithms.vertex_pulling.pull_vertices`.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
        Any space with a motion validator (a Dubins car's too: every new
        segment is tested in the path's direction and every candidate path
        compared in ``si.distance`` along it). A ``PolygonMap`` space is
        processed exactly on its coordinates, with batched tests where the
        algorithm allows.
    clearance : float, keyword-only
        As for :class:`~ptr_ompl.PostTriangularRewiring` (polygon maps only).
    check_input : bool, keyword-only
        Validate the input path first (default True).
    window : int or None, keyword-only
        Largest jump (in waypoints) of the first shortcut step (default 16;
        None: any jump).
    max_pairs : int or None, keyword-only
        About how many segments one shortcut step may test (default 640; the
        window shrinks on long paths; None: no limit, quadratic in the length).
    resolution : float or None, keyword-only
        How finely slides and chords are located, in the space's distance
        units. None (default): ``fraction`` of the leg.
    fraction : float, keyword-only
        The relative resolution used when ``resolution`` is None (1/256).
    tolerance : float, keyword-only
        Two sweeps in a row gaining less than this share of the length count
        as converged (default 1e-3).
    max_sweeps : int, keyword-only
        Most sweeps (default 50).
    dense_points : int or None, keyword-only
        About how many pieces the dense-jump step cuts the input into
        (default 32; None: no dense-jump step).
    dense_pairs : int, keyword-only
        The most jumps the dense-jump step tests (default 400).
    max_checks : int or None, keyword-only
        Budget of segment tests (``si.checkMotion`` calls; on a polygon map
        every segment of a batched exact test counts), never exceeded; the
        input's validation is not part of it. When it runs out, the step in
        progress counts its untested segments as blocked and the run stops
        after it with the path so far (valid: every change was tested).
        Default None: no limit.
    max_time : float or None, keyword-only
        The same, in seconds on a monotonic clock (default None).

    Attributes
    ----------
    last_stats : Stats
        After a call: sweeps (``passes``), motion checks and calls, states
        removed and inserted; ``stopped`` when a budget ran out.
    """

    name = "VertexPulling"
    budgets = ("max_checks", "max_time")

    def __init__(self, si: ob.SpaceInformation, *, clearance: float = 0.0, check_input: bool = True,
                 window: int | None = DEFAULT_WINDOW, max_pairs: int | None = DEFAULT_MAX_PAIRS,
                 resolution: float | None = None, fraction: float = DEFAULT_PULL_FRACTION,
                 tolerance: float = DEFAULT_TOLERANCE, max_sweeps: int = DEFAULT_MAX_SWEEPS,
                 dense_points: int | None = DEFAULT_DENSE_POINTS, dense_pairs: int = DEFAULT_DENSE_PAIRS,
                 max_checks: int | None = None, max_time: float | None = None) -> None:
        super().__init__(si, clearance=clearance, check_input=check_input)
        self.window = check_int(window, "window", 2, allow_none=True)
        self.max_pairs = check_int(max_pairs, "max_pairs", 1, allow_none=True)
        self.resolution = check_positive(resolution, "resolution", allow_none=True)
        self.fraction = check_fraction(fraction, "fraction")
        self.tolerance = check_tolerance(tolerance)
        self.max_sweeps = check_int(max_sweeps, "max_sweeps", 1)
        self.dense_points = check_int(dense_points, "dense_points", 2, allow_none=True)
        self.dense_pairs = check_int(dense_pairs, "dense_pairs", 1)
        self.max_checks, self.max_time = self._set_budgets(max_checks, max_time)

    def _options(self, core):
        return {"window": self.window, "max_pairs": self.max_pairs, "resolution": self.resolution,
                "fraction": self.fraction, "tolerance": self.tolerance, "max_sweeps": self.max_sweeps,
                "dense_points": self.dense_points, "dense_pairs": self.dense_pairs,
                "stats": core.stats, "budget": core.budget}

    def shorten_points(self, core: CheckingCore, xy: NDArray[np.float64]) -> NDArray[np.float64]:
        planar = _planar_callables(core.world, core.segment_clearance)
        can_connect, interpolate, distance = planar.pop("can_connect"), planar.pop("interpolate"), planar.pop("distance")
        result = pull_vertices(_planar_points(xy), can_connect, interpolate, distance, **planar, **self._options(core))
        return np.array(result, dtype=float).reshape(-1, 2)

    def shorten_states(self, core: CheckingCore, states: list) -> list:
        si = core.si
        # One motion check costs far more than a Python call here, so the shortcut steps test lazily.
        # symmetric=False: OMPL's Reeds-Shepp space says its interpolation is symmetric, but where two
        # curves tie a -> b and b -> a differ (tests/test_spaces_properties.py, draw 404): test forward only
        return pull_vertices(list(states), core.motion_test(), _space_interpolate(si), si.distance, lazy=True,
                             symmetric=False, **self._options(core))


register_post_processor("MidpointInterpolation", MidpointInterpolation)
register_post_processor("BidirectionalInterpolation", BidirectionalInterpolation)
register_post_processor("VertexPulling", VertexPulling)
