"""How PTR's cost grows: dense valid paths of 10^2 .. 10^5 waypoints, and the fan worst case.

The ``scaling`` subcommand of ``python -m studies.reliability``
(``docs/reliability.md``): motion checks and time of PTR on the polygon fast
path and through ``si.checkMotion``, and the worst case of Algorithm 1's
repeated passes (``n - 1`` passes, ``(n - 1)(n - 2) / 2`` checks).
"""

from __future__ import annotations

import time

import numpy as np
from ompl import base as ob

from ptr_ompl.adapters import path_from_array, path_to_array, seed_ompl
from ptr_ompl.algorithms import Stats, post_triangular_rewiring
from ptr_ompl.maps import load_map
from ptr_ompl.postprocessors import PostTriangularRewiring
from .worlds import DEFAULT_PLAN_TIME, DEFAULT_RESOLUTION, discrete_space_information, fan_world, plan_exact_path

__all__ = ["SCALING_SIZES", "WORST_CASE_SIZES", "JITTER", "JITTER_ROUNDS", "dense_path", "scaling", "worst_case",
           "format_scaling", "format_worst_case"]

DEFAULT_SEED = 0
SCALING_SIZES = (100, 1_000, 10_000, 100_000)
WORST_CASE_SIZES = (100, 300, 1_000)
JITTER = 2.0                     # px: how far the dense scaling paths wander off the RRT path
JITTER_ROUNDS = 8


def dense_path(world, xy, n, rng):
    """``xy`` subdivided to ``n`` waypoints, each inner one jittered by up to JITTER px where that stays valid."""
    si = world.simple_setup().getSpaceInformation()
    path = path_from_array(si, xy)
    path.interpolate(n)
    dense = path_to_array(path)
    for round_ in range(JITTER_ROUNDS):
        moved = dense.copy()
        moved[1:-1] += rng.uniform(-JITTER, JITTER, (len(dense) - 2, 2))
        # keep a move only where both of its segments stay free with the neighbours' old positions
        ok = np.zeros(len(dense), dtype=bool)
        ok[1:-1] = (world.segments_free(dense[:-2], moved[1:-1]) & world.segments_free(moved[1:-1], dense[2:]))
        # never move two neighbours in one round: each move was tested against unmoved neighbours
        ok[1:-1] &= np.arange(1, len(dense) - 1) % 2 == round_ % 2
        dense[ok] = moved[ok]
    if not world.path_free(dense):
        raise AssertionError("dense path construction produced a colliding path")
    return dense


class _ExactPythonValidator(ob.MotionValidator):
    """An exact Python MotionValidator that is not a PolygonMotionValidator: PTR's generic route."""

    def __init__(self, si, world):
        super().__init__(si)
        self.world = world

    def checkMotion(self, s1, s2):
        return self.world.segment_free((s1[0], s1[1]), (s2[0], s2[1]))


def _generic_si(world):
    si = discrete_space_information(world, DEFAULT_RESOLUTION)
    si.setMotionValidator(_ExactPythonValidator(si, world))
    si.setup()
    return si


def _time_rewire(si, xy):
    path = path_from_array(si, xy)
    ptr = PostTriangularRewiring(si)
    start = time.perf_counter()
    ptr.shorten(path)
    seconds = time.perf_counter() - start
    return ptr.last_stats, seconds, path.getStateCount()


def scaling(*, sizes=SCALING_SIZES, seed=DEFAULT_SEED, map_name="map1", time_limit=DEFAULT_PLAN_TIME):
    """PTR's motion checks and time on dense valid paths of each size, fast path and generic route."""
    seed_ompl(seed)
    rng = np.random.default_rng(seed)
    world = load_map(map_name)
    xy = None
    while xy is None:
        xy = plan_exact_path(world, time_limit=time_limit)
    rows = []
    for n in sizes:
        dense = dense_path(world, xy, n, rng)
        for route, si in (("polygon (batched)", world.simple_setup().getSpaceInformation()),
                          ("si.checkMotion (serial)", _generic_si(world))):
            stats, seconds, kept = _time_rewire(si, dense)
            rows.append(dict(n=n, route=route, passes=stats.passes, checks=stats.checks, calls=stats.test_calls,
                             input_checks=stats.input_checks, kept=kept, seconds=seconds))
    return rows


def worst_case(*, sizes=WORST_CASE_SIZES):
    """PTR on :func:`fan_world` paths: passes and checks against the bound ``(n-1)(n-2)/2``."""
    rows = []
    for n in sizes:
        world, points = fan_world(n)
        xy = np.asarray(points)
        _check_fan(world, xy)
        serial = Stats()
        start = time.perf_counter()
        kept = post_triangular_rewiring(list(range(n)), lambda i, j: world.segment_free(xy[i], xy[j]), stats=serial)
        serial_seconds = time.perf_counter() - start
        stats, seconds, kept_states = _time_rewire(world.simple_setup().getSpaceInformation(), xy)
        if kept != [0, n - 1] or kept_states != 2:
            raise AssertionError(f"fan {n}: PTR kept {len(kept)} / {kept_states} waypoints, expected 2")
        rows.append(dict(n=n, bound=(n - 1) * (n - 2) // 2, serial_passes=serial.passes, serial_checks=serial.checks,
                         serial_seconds=serial_seconds, batched_passes=stats.passes, batched_checks=stats.checks,
                         batched_calls=stats.test_calls, batched_seconds=seconds))
    return rows


def _check_fan(world, xy):
    """The fan's design, tested exactly: neighbours see each other and the goal; chords (i, i+2) are blocked."""
    n = len(xy)
    if not world.segments_free(xy[:-1], xy[1:]).all():
        raise AssertionError("fan: consecutive waypoints do not see each other")
    if not world.segments_free(xy[:-1], np.repeat(xy[-1:], n - 1, axis=0)).all():
        raise AssertionError("fan: a waypoint does not see the goal")
    if world.segments_free(xy[:-3], xy[2:-1]).any():
        raise AssertionError("fan: a chord (i, i+2) is free")


def format_scaling(rows):
    """The rows of :func:`scaling` as a Markdown table."""
    lines = ["| waypoints | route | passes | motion checks | checks per waypoint | calls | input checks | kept "
             "| time (s) | us per waypoint |",
             "| ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    for r in rows:
        lines.append(f"| {r['n']:,} | {r['route']} | {r['passes']} | {r['checks']:,} | {r['checks'] / r['n']:.2f} "
                     f"| {r['calls']:,} | {r['input_checks']:,} | {r['kept']} | {r['seconds']:.3f} "
                     f"| {1e6 * r['seconds'] / r['n']:.1f} |")
    return "\n".join(lines)


def format_worst_case(rows):
    """The rows of :func:`worst_case` as a Markdown table."""
    lines = ["| waypoints n | bound (n-1)(n-2)/2 | serial passes | serial checks | serial time (s) "
             "| batched passes | batched checks | batched calls | batched time (s) |",
             "| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    for r in rows:
        lines.append(f"| {r['n']:,} | {r['bound']:,} | {r['serial_passes']:,} | {r['serial_checks']:,} "
                     f"| {r['serial_seconds']:.2f} | {r['batched_passes']:,} | {r['batched_checks']:,} "
                     f"| {r['batched_calls']:,} | {r['batched_seconds']:.2f} |")
    return "\n".join(lines)


# -- command line ------------------------------------------------------------------------------------------
