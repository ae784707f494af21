"""The pure algorithms: no OMPL, no map classes, no plotting.

Points are opaque objects and the geometry comes from callables, or, for the
two exact geometric algorithms, from a *world* object with the interface of
:class:`ptr_ompl.maps.PolygonMap` (``free_region``, ``segments_free``, ...).

* :mod:`.rewiring`: Post Triangular Rewiring (Kang & Jung 2021), Algorithms 1-2.
* :mod:`.midpoint`: midpoint and bidirectional interpolation.
* :mod:`.subsequence`: the shortest subsequence (optimal PTR-style shortcuts).
* :mod:`.vertex_pulling` (with its :mod:`.dense_jumps` step): vertex pulling.
* :mod:`.taut_dropin` (a subpackage: the shortcutter's steps, its schedule, the path, the walk): the
  drop-in post-processor's algorithm, in validity-checker calls on the discrete validator's own states.
* :mod:`.primitives` and :mod:`.options`: the callables and option checks those share;
  :mod:`.budget`: :class:`~.budget.Budget`, the one budget of the iterating ones (a count in a declared
  unit and seconds); :mod:`.stats`: :class:`~.stats.Stats`, the one record of what a call did.
* :mod:`.visibility_graph`: the exact shortest path (visibility graph + Dijkstra).
* :mod:`.taut_string` (over :mod:`.triangulation`): the shortest homotopic path.
* :mod:`.world`: :class:`~.world.PolygonWorld`, what those two geometric algorithms read of a world.
"""

from ..deprecation import moved_names
from .budget import Budget
from .midpoint import bidirectional_interpolation, midpoint_interpolation
from .rewiring import post_triangular_rewiring, post_triangular_rewiring_batched
from .stats import DropInCounts, Stats
from .visibility_graph import shortest_path, shortest_path_length
from .subsequence import shortest_subsequence
from .taut_string import homotopic_shortest_path, homotopic_shortest_path_length
from .taut_dropin import taut_dropin
from .vertex_pulling import pull_vertices

__all__ = [
    "Stats", "DropInCounts", "Budget", "post_triangular_rewiring", "post_triangular_rewiring_batched",
    "midpoint_interpolation", "bidirectional_interpolation", "shortest_subsequence", "pull_vertices", "taut_dropin",
    "shortest_path", "shortest_path_length", "homotopic_shortest_path", "homotopic_shortest_path_length",
]


def _check_budget(max_checks=None, max_time=None, **kwargs):
    return Budget(max_checks, max_time, **kwargs)


__getattr__ = moved_names(__name__, {
    "RewireStats": ("ptr_ompl.algorithms.Stats (the one stats record)", lambda: Stats),
    "CheckBudget": ("ptr_ompl.algorithms.Budget (the one budget)", lambda: _check_budget),
})
