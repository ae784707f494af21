"""The pure PTR algorithm, tested without OMPL."""

import random

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ptr_ompl.algorithms.stats import Stats
from ptr_ompl.algorithms.rewiring import post_triangular_rewiring, post_triangular_rewiring_batched
from worlds import polyline_length, worlds_with_paths


def always(a, b):
    return True


def never(a, b):
    return False


@pytest.mark.parametrize("points", [[], [1], [1, 2]])
def test_short_inputs_come_back_unchanged(points):
    stats = Stats()
    assert post_triangular_rewiring(points, always, stats=stats) == points
    assert post_triangular_rewiring_batched(points, lambda pairs: [True] * len(pairs)) == points
    assert stats.checks == 0 and stats.passes == 0


def test_three_points_free_triangle_removes_the_middle():
    assert post_triangular_rewiring([0, 1, 2], always) == [0, 2]


def test_blocked_everywhere_keeps_everything_and_takes_one_pass():
    stats = Stats()
    assert post_triangular_rewiring(list(range(6)), never, stats=stats) == list(range(6))
    assert stats.passes == 1 and stats.checks == 4 and stats.removed == 0


def test_input_is_not_modified_and_a_new_list_is_returned():
    points = [0, 1, 2, 3]
    result = post_triangular_rewiring(points, always)
    assert points == [0, 1, 2, 3] and result is not points


def test_focus_stays_after_a_deletion_as_in_algorithm_1():
    # 0-2 free, then 0-3 blocked: the focus advances to 2 (the survivor), which reaches 4.
    free = {(0, 2), (2, 4)}
    calls = []

    def can_connect(a, b):
        calls.append((a, b))
        return (a, b) in free

    assert post_triangular_rewiring([0, 1, 2, 3, 4], can_connect) == [0, 2, 4]
    # pass 1: (0,2) free, (0,3) blocked, (2,4) free; pass 2: (0,4) blocked
    assert calls == [(0, 2), (0, 3), (2, 4), (0, 4)]


def test_repeats_passes_until_nothing_changes():
    # Reaching 0 -> 4 needs a second pass: pass 1 leaves [0, 2, 4].
    free = {(0, 2), (2, 4), (0, 4)}
    stats = Stats()
    result = post_triangular_rewiring([0, 1, 2, 3, 4], lambda a, b: (a, b) in free, stats=stats)
    assert result == [0, 4]
    assert stats.passes == 3 and stats.removed == 3


def test_points_of_any_dimension():
    pts = [np.array([0.0, 0.0, 0.0]), np.array([1.0, 1.0, 1.0]), np.array([2.0, 0.0, 2.0])]
    out = post_triangular_rewiring(pts, always)
    assert len(out) == 2 and out[0] is pts[0] and out[1] is pts[2]


def random_oracle(seed, p):
    rnd = random.Random(seed)
    table = {}

    def can_connect(a, b):
        if (a, b) not in table:
            table[(a, b)] = rnd.random() < p
        return table[(a, b)]

    return can_connect


@given(n=st.integers(0, 60), seed=st.integers(0, 10**6), p=st.floats(0.0, 1.0))
def test_batched_gives_exactly_the_serial_result(n, seed, p):
    oracle = random_oracle(seed, p)
    points = list(range(n))
    serial = post_triangular_rewiring(points, oracle)
    batched = post_triangular_rewiring_batched(points, lambda pairs: [oracle(points[i], points[j]) for i, j in pairs])
    assert batched == serial


@given(n=st.integers(3, 60), seed=st.integers(0, 10**6), p=st.floats(0.0, 1.0))
def test_result_is_a_fixpoint_subsequence_with_endpoints(n, seed, p):
    oracle = random_oracle(seed, p)
    points = list(range(n))
    result = post_triangular_rewiring(points, oracle)
    assert result[0] == 0 and result[-1] == n - 1
    assert result == sorted(result) and len(set(result)) == len(result)
    assert not any(oracle(result[i], result[i + 2]) for i in range(len(result) - 2))
    assert post_triangular_rewiring(result, oracle) == result


@given(n=st.integers(3, 60), seed=st.integers(0, 10**6), p=st.floats(0.0, 1.0))
def test_batched_asks_for_each_segment_once_and_counts_what_it_asked(n, seed, p):
    oracle = random_oracle(seed, p)
    asked = []

    def connect_many(pairs):
        asked.extend(pairs)
        return [oracle(i, j) for i, j in pairs]

    stats = Stats()
    post_triangular_rewiring_batched(range(n), connect_many, stats=stats)
    assert len(asked) == len(set(asked)) == stats.checks


def test_batched_rejects_a_wrong_number_of_answers():
    with pytest.raises(ValueError, match="results for"):
        post_triangular_rewiring_batched([0, 1, 2, 3], lambda pairs: [True])


@settings(max_examples=60, deadline=None)
@given(worlds_with_paths())
def test_geometric_properties_on_generated_worlds(case):
    world, points = case
    stats = Stats()
    result = post_triangular_rewiring(points, world.segment_free, stats=stats)
    assert result[0] == points[0] and result[-1] == points[-1]
    assert world.path_free(result)
    assert polyline_length(result) <= polyline_length(points) + 1e-9
    assert stats.removed == len(points) - len(result)


def test_generated_worlds_leave_ptr_more_than_two_points():
    # The property above is only worth something if its results are not the straight segment.
    from worlds import NONTRIVIAL_SHARE, SHARE_SAMPLE, sample

    kept = [len(post_triangular_rewiring(points, world.segment_free))
            for world, points in sample(worlds_with_paths(), SHARE_SAMPLE)]
    nontrivial = sum(k > 2 for k in kept)
    assert nontrivial >= NONTRIVIAL_SHARE * len(kept), f"{nontrivial}/{len(kept)} results keep > 2 points"


def test_batched_counts_no_call_for_a_pass_that_tests_nothing():
    serial, batched = Stats(), Stats()
    assert post_triangular_rewiring([0, 1, 2], always, stats=serial) == [0, 2]
    assert post_triangular_rewiring_batched([0, 1, 2], lambda pairs: [True] * len(pairs), stats=batched) == [0, 2]
    assert (batched.passes, batched.test_calls, batched.checks) == (serial.passes, 1, 1) == (2, 1, 1)
