"""Post Triangular Rewiring as an OMPL post-processor: the paper's Algorithms 1-2 on an ``og.PathGeometric``."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from ompl import base as ob

from ..adapters import CheckingCore
from ..algorithms import post_triangular_rewiring, post_triangular_rewiring_batched
from .base import PathPostProcessor, register_post_processor

__all__ = ["PostTriangularRewiring"]


class PostTriangularRewiring(PathPostProcessor):
    """Post Triangular Rewiring (Kang & Jung, IJFIS 21(3), 2021) as an OMPL path post-processor.

    For each waypoint, while the segment to the waypoint two ahead is free,
    the waypoint in between is deleted; whole passes repeat until one changes
    nothing (the paper's Algorithms 1-2, :func:`ptr_ompl.algorithms.post_triangular_rewiring`).
    It only deletes states, so the result is a subsequence of the input.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
        The space the paths live in. Segments are tested with
        ``si.checkMotion``, so any state space with a motion validator works.
        When ``si`` comes from :meth:`PolygonMap.simple_setup`, segments are
        tested exactly and in vectorized batches with the same result.
    clearance : float, keyword-only
        The paper's minimum clearance epsilon (default 0): a new segment is
        accepted only if every point of it is at least ``clearance`` from every
        obstacle. Honoured exactly when ``si`` comes from a ``PolygonMap``; for
        any other space a positive value raises
        :class:`~ptr_ompl.errors.StateSpaceError` (put the clearance in that
        space's validity checker instead).
    check_input : bool, keyword-only
        Validate the input path (default True) and raise
        :class:`~ptr_ompl.errors.PathError` if it collides, instead of
        silently deleting colliding states. On a polygon map the whole path
        is tested first (one GEOS predicate on the polyline). Through a
        generic ``si`` the validation is lazy: every state is tested with
        ``si.isValid`` first (a colliding state raises), and after the
        rewiring only the input segments that survive into the output get
        ``si.checkMotion`` (one that collides raises); a colliding input
        segment that a tested shortcut replaced is dropped with the states
        it deletes, and the result is valid. On a valid input the result is
        exactly Algorithms 1-2's.
    max_checks : int or None, keyword-only
        Budget of segment tests, never exceeded: ``si.checkMotion`` calls,
        or on a polygon map every segment of the batched exact tests
        (speculative ones included). The input's validation is not part of
        it (``last_stats.input_checks``). PTR can stop after any test: every
        deletion was tested, so the path so far is the result. Default
        None: passes until one changes nothing.
    max_time : float or None, keyword-only
        The same, in seconds on a monotonic clock (default None).

    Attributes
    ----------
    last_stats : Stats
        After a call: passes, motion checks (``checks``, plus
        ``input_checks`` for the validation), states removed; ``stopped``
        is ``"max_checks"`` or ``"max_time"`` if a budget ran out.
    """

    name = "PTR"
    budgets = ("max_checks", "max_time")
    lazy_input_check = True

    def __init__(self, si: ob.SpaceInformation, *, clearance: float = 0.0, check_input: bool = True,
                 max_checks: int | None = None, max_time: float | None = None) -> None:
        super().__init__(si, clearance=clearance, check_input=check_input)
        self.max_checks, self.max_time = self._set_budgets(max_checks, max_time)

    def shorten_points(self, core: CheckingCore, xy: NDArray[np.float64]) -> NDArray[np.float64]:
        keep = post_triangular_rewiring_batched(range(len(xy)), core.connect_many(xy), stats=core.stats,
                                                budget=core.budget)
        return xy[keep]

    def shorten_states(self, core: CheckingCore, states: list) -> list:
        si = core.si
        no_longer = None
        if not core.traits.metric:
            # no triangle inequality (a Dubins car's space): a deletion must not lengthen the path
            distance = si.distance

            def no_longer(a, b, c):
                return distance(a, c) <= distance(a, b) + distance(b, c)
        return post_triangular_rewiring(states, si.checkMotion, stats=core.stats, budget=core.budget,
                                        no_longer=no_longer)


register_post_processor("PTR", PostTriangularRewiring)
