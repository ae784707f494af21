"""The generated worlds of tests/worlds.py put something in the way (issue 12).

The property tests on ``worlds_with_paths`` check "never longer", "fixpoint",
"subsequence", "taut" and the like; on a path whose end sees its start the
answer is the straight segment and those checks say little. These tests look
at a fixed sequence of the generator's own draws.
"""

import math

import numpy as np

from ptr_ompl.algorithms import homotopic_shortest_path
from worlds import NONTRIVIAL_SHARE, blocked_world, polyline_length, sample, slab_world, worlds_with_paths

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


def test_slab_worlds_are_valid_and_blocked_and_their_segment_test_is_conservative():
    rng = np.random.default_rng(3)
    for dim in (2, 3, 4):
        free = 0
        for _ in range(10):
            world, points = slab_world(rng, dim)
            assert len(points) >= 4 and world.path_free(points)
            assert not world.segment_free(points[0], points[-1])
            # a segment the conservative test calls free has every sampled point free
            for _ in range(10):
                a = rng.uniform(0, 1, dim)
                b = a + rng.normal(0, 0.2, dim)
                if world.segment_free(a, b):
                    free += 1
                    assert all(world.is_free(a + t * (b - a)) for t in np.linspace(0, 1, 100))
            assert not world.is_free(np.full(dim, 1.5)) and not world.is_free(np.full(dim, -0.1))
        assert free >= 10                          # the check above was not vacuous
