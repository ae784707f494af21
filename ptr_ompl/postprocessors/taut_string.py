"""The taut string (:func:`ptr_ompl.algorithms.taut_string.homotopic_shortest_path`) as an OMPL path post-processor."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from ompl import base as ob

from ..adapters import CheckingCore
from ..adapters.spaces import space_name
from ..algorithms import homotopic_shortest_path
from ..errors import StateSpaceError
from .base import PathPostProcessor, register_post_processor

__all__ = ["HomotopicShortestPath"]


class HomotopicShortestPath(PathPostProcessor):
    """Replace a path by the shortest path of its homotopy class (the taut string), in place.

    The result is what any post-processor that only shortcuts, deletes or
    moves states without crossing an obstacle converges to at best: the
    path pulled tight around the obstacles it winds past (Hershberger &
    Snoeyink 1994; see :mod:`ptr_ompl.algorithms.taut_string`). It keeps the first and last
    state and bends only at obstacle and map corners; it touches those
    corners, which the project's semantics allow.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
        Must come from :meth:`PolygonMap.simple_setup` (R^2 with the exact
        polygon checkers): the string is computed on the polygon map itself.
    clearance : float, keyword-only
        Must be 0 (the default): the exact taut string touches corners, so a
        clearance is not supported (neither on the post-processor nor in the
        ``si``'s checkers).
    check_input : bool, keyword-only
        Validate the input path first (default True). The string is only
        defined for a valid path, so an invalid one raises
        :class:`~ptr_ompl.errors.PathError` either way.

    Raises
    ------
    StateSpaceError
        When ``si`` is not backed by a ``PolygonMap``, or a clearance is asked for.

    Attributes
    ----------
    last_stats : Stats
        After a call: ``removed`` input states not in the result,
        ``inserted`` result states that were not in the input (corners the
        string bends at), ``passes`` 1. No motion checks are spent
        (``checks == 0``): the string is computed from the map, not by trial.
    """

    name = "HomotopicShortestPath"

    def __init__(self, si: ob.SpaceInformation, *, clearance: float = 0.0, check_input: bool = True) -> None:
        super().__init__(si, clearance=clearance, check_input=check_input)
        if self.world is None:
            raise StateSpaceError(
                f"HomotopicShortestPath needs a SpaceInformation from PolygonMap.simple_setup; "
                f"the space {space_name(si.getStateSpace())!r} has no polygon map behind it"
            )
        if self.segment_clearance > 0.0:
            raise StateSpaceError(
                f"clearance {self.segment_clearance:g} is not supported: the exact taut string "
                "touches corners; use clearance 0"
            )

    def shorten_points(self, core: CheckingCore, xy: NDArray[np.float64]) -> NDArray[np.float64]:
        stats, world = core.stats, core.world
        assert world is not None          # the template calls this on the exact route only
        string = homotopic_shortest_path(world, xy)
        before = {tuple(p) for p in xy.tolist()}
        after = {tuple(p) for p in string.tolist()}
        stats.passes = 1
        stats.removed = sum(1 for p in xy.tolist() if tuple(p) not in after)
        stats.inserted = sum(1 for p in string.tolist() if tuple(p) not in before)
        return string

    def shorten_states(self, core: CheckingCore, states: list) -> list:
        raise StateSpaceError("HomotopicShortestPath works only on PolygonMap spaces: si's checkers are not the exact "
                              "polygon checkers of PolygonMap.simple_setup (any more)")


register_post_processor("HomotopicShortestPath", HomotopicShortestPath)
