"""The generated worlds of tests/worlds.py put something in the way (issue 12).

The property tests on ``worlds_with_paths`` check "never longer", "fixpoint",
"subsequence", "taut" and the like; on a path whose end sees its start the
answer is the straight segment and those checks say little. These tests look
at a fixed sequence of the generator's own draws.
"""

import math

import numpy as np

from ptr_ompl import homotopic_shortest_path
from worlds import NONTRIVIAL_SHARE, blocked_world, polyline_length, sample, worlds_with_paths

COUNT = 100


def test_drawn_paths_are_valid_and_their_ends_do_not_see_each_other():
    cases = sample(worlds_with_paths(), COUNT)
    assert len(cases) == COUNT
    for world, points in cases:
        assert len(points) >= 3 and len(set(points)) == len(points)
        assert world.path_free(points)
        assert tuple(world.start) == points[0] and tuple(world.goal) == points[-1]
    blocked = sum(not world.segment_free(points[0], points[-1]) for world, points in cases)
    assert blocked >= NONTRIVIAL_SHARE * COUNT, f"the straight start-end segment is blocked in {blocked}/{COUNT}"
    # not one world drawn again and again
    assert len({(points[0], points[-1]) for _, points in cases}) >= 0.9 * COUNT


def test_drawn_paths_wind_around_an_obstacle():
    # The shortest path in the path's own homotopy class bends at an obstacle: it is not the straight
    # segment, and it is longer than the straight distance.
    cases = sample(worlds_with_paths(), COUNT)
    bent = 0
    for world, points in cases:
        string = homotopic_shortest_path(world, points)
        bent += len(string) > 2 and polyline_length(string) > math.dist(points[0], points[-1]) + 1e-6
    assert bent >= NONTRIVIAL_SHARE * COUNT, f"{bent}/{COUNT} paths wind around an obstacle"


def test_the_builder_is_deterministic_in_its_generator():
    (w1, p1), (w2, p2) = (blocked_world(np.random.default_rng(7)) for _ in range(2))
    assert p1 == p2 and w1.to_dict() == w2.to_dict()
    assert blocked_world(np.random.default_rng(8))[1] != p1
