"""Budgets (``max_checks``, ``max_time``) of the iterating post-processors and their pure algorithms.

A check is one segment test: a ``can_connect`` call, one pair of a batched
``connect_many`` call, one ``si.checkMotion`` call (the input's validation
is counted apart, in ``input_checks``). The properties: a budget is never
exceeded (no overshoot), a cut run still returns a valid path that is no
longer than the input and keeps its end points, the same budget gives the
same result, a budget the run does not reach changes nothing, and
``stats.stopped`` says whether the budget cut the run. No test measures time:
``max_time`` is only tried with 0 and a huge value.
"""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from ompl import util as ou

from ptr_ompl import ParameterError, PolygonMap, path_from_array, path_to_array
from ptr_ompl.algorithms.budget import Budget
from ptr_ompl.algorithms.midpoint import bidirectional_interpolation, midpoint_interpolation
from ptr_ompl.algorithms.options import check_budgets
from ptr_ompl.algorithms.primitives import euclidean_distance_many, linear_interpolate_many
from ptr_ompl.algorithms.stats import Stats
from ptr_ompl.algorithms.rewiring import post_triangular_rewiring, post_triangular_rewiring_batched
from ptr_ompl.algorithms.vertex_pulling import pull_vertices
from ptr_ompl.benchmark.setups import make_setup
from ptr_ompl.postprocessors import POST_PROCESSORS
from worlds import polyline_length, rrt_path, worlds_with_paths

ou.setLogLevel(ou.LogLevel.LOG_NONE)

BUDGETED = ["PTR", "MidpointInterpolation", "BidirectionalInterpolation", "VertexPulling"]
SETTINGS = settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])


# -- the pure algorithms, with the checks counted outside them ---------------------------------------------

class Counted:
    """A world's exact segment tests (scalar and batched) that count every segment they test."""

    def __init__(self, world):
        self.world = world
        self.count = 0

    def can_connect(self, a, b):
        self.count += 1
        return self.world.segment_free(a, b)

    def connect_many(self, points, pairs):
        self.count += len(pairs)
        xy = np.asarray(points, dtype=float)
        index = np.asarray(pairs, dtype=np.intp)
        return self.world.segments_free(xy[index[:, 0]], xy[index[:, 1]]).tolist()

    def pairs_free(self, points):
        """``connect_many(pairs)`` over index pairs into ``points``, as the batched PTR takes it."""
        return lambda pairs: self.connect_many(points, pairs)


def run_pure(method, world, points, **budget):
    """``(result, segments tested, stats)`` of one pure algorithm on ``points``."""
    test, stats = Counted(world), Stats()
    if method == "PTR":
        result = post_triangular_rewiring(points, test.can_connect, stats=stats, **budget)
    elif method == "PTR batched":
        keep = post_triangular_rewiring_batched(range(len(points)), test.pairs_free(points), stats=stats, **budget)
        result = [points[k] for k in keep]
    elif method == "VertexPulling":
        result = pull_vertices(points, test.can_connect, connect_many=test.connect_many,
                               interpolate_many=linear_interpolate_many, distance_many=euclidean_distance_many,
                               stats=stats, **budget)
    else:
        function = {"Midpoint": midpoint_interpolation, "Bidirectional": bidirectional_interpolation}[method]
        result = function(points, test.can_connect, stats=stats, **budget)
    return result, test.count, stats


def assert_valid_result(world, points, result):
    assert world.path_free(result)
    assert polyline_length(result) <= polyline_length(points) * (1 + 1e-12) + 1e-9
    assert tuple(result[0]) == tuple(points[0]) and tuple(result[-1]) == tuple(points[-1])


PURE = ["PTR", "PTR batched", "Midpoint", "Bidirectional", "VertexPulling"]


@SETTINGS
@given(worlds_with_paths())
def test_pure_budgets_are_never_exceeded_and_cut_runs_stay_valid(case):
    world, points = case
    for method in PURE:
        full, needed, full_stats = run_pure(method, world, points)
        assert full_stats.stopped == "" and full_stats.checks == needed
        for budget in sorted({0, 1, 2, needed // 3, needed // 2, needed - 1, needed, needed + 7} - {-1}):
            result, used, stats = run_pure(method, world, points, max_checks=budget)
            assert used == stats.checks <= budget, (method, budget)
            assert_valid_result(world, points, result)
            if budget >= needed:           # the budget was never reached: the run is the unlimited one
                assert result == full and stats.stopped == ""
            else:                          # the run needs more: its (budget+1)-th test was refused
                assert stats.stopped == "max_checks" and used == budget
            again, _, _ = run_pure(method, world, points, max_checks=budget)
            assert again == result        # deterministic


@pytest.mark.parametrize("method", PURE)
def test_pure_time_budgets_zero_and_huge(method):
    world = PolygonMap(100, 100, [[(40, 0), (60, 0), (60, 70), (40, 70)]], (10, 10), (90, 10))
    points = [(10.0, 10.0), (20.0, 50.0), (30.0, 80.0), (50.0, 85.0), (70.0, 80.0), (80.0, 40.0), (90.0, 10.0)]
    full, needed, _ = run_pure(method, world, points)
    assert needed > 0 and full != points
    result, used, stats = run_pure(method, world, points, max_time=0.0)
    assert (result, used, stats.stopped) == (points, 0, "max_time")
    result, used, stats = run_pure(method, world, points, max_time=1e9, max_checks=10**9)
    assert (result, used, stats.stopped) == (full, needed, "")


def test_check_budget_grants_what_is_left():
    budget = Budget(5)
    assert [budget.grant(2), budget.grant(2), budget.grant(2), budget.grant(2)] == [2, 2, 1, 0]
    assert budget.used == 5 and budget.stopped == "max_checks"
    exact = Budget(4)
    assert exact.grant(4) == 4 and exact.stopped == ""       # spending all of it is not running out
    ticks = iter([0.0, 0.5, 1.5])
    timed = Budget(max_time=1.0, clock=lambda: next(ticks))   # a fake clock: no real time is measured
    assert timed.grant(3) == 3 and timed.grant(3) == 0 and timed.stopped == "max_time"


@pytest.mark.parametrize("bad", [-1, 1.5, float("nan"), True, "10", float("inf")])
def test_bad_max_checks_raise(bad):
    with pytest.raises(ParameterError, match="max_checks"):
        check_budgets(bad, None)


@pytest.mark.parametrize("bad", [-1.0, -1e-9, float("nan"), True, "1"])
def test_bad_max_time_raise(bad):
    with pytest.raises(ParameterError, match="max_time"):
        check_budgets(None, bad)


def test_good_budgets_pass():
    assert check_budgets(0, 0) == (0, 0.0)
    assert check_budgets(np.int64(3), float("inf")) == (3, math.inf)
    assert check_budgets(None, None) == (None, None)


# -- the OMPL post-processors: the polygon fast path and two plain si --------------------------------------

WORLD = PolygonMap(200, 200, [[(40, 0), (50, 0), (50, 160), (40, 160)], [(90, 40), (100, 40), (100, 200), (90, 200)],
                              [(140, 0), (150, 0), (150, 160), (140, 160)]], (10, 10), (190, 190), step=15, name="maze")


@pytest.fixture(scope="module")
def raw_xy():
    xy = path_to_array(rrt_path(WORLD, 3, time_limit=5.0).getSolutionPath())
    assert len(xy) > 10
    return xy


CHECKERS = ["exact", "si", "discrete"]       # exact: the polygon fast path; si: counted checkMotion; discrete: OMPL's


def process(checker, name, xy, **options):
    """``(result coordinates, post-processor, checkMotion calls counted by the si validator or None)``."""
    setup = make_setup(WORLD, checker)
    setup.ss.setup()                             # applies the discrete validator's resolution (solve would)
    si = setup.si
    path = path_from_array(si, xy)
    processor = POST_PROCESSORS[name](si, **options)
    before = setup.validator.checks if checker == "si" else None
    processor.shorten(path)
    counted = setup.validator.checks - before if checker == "si" else None
    assert setup.valid_own(path)                 # valid under the checker it was given
    return path_to_array(path), processor, counted


@pytest.mark.parametrize("checker", CHECKERS)
@pytest.mark.parametrize("name", BUDGETED)
def test_post_processor_budgets(checker, name, raw_xy):
    full, unlimited, _ = process(checker, name, raw_xy)
    needed = unlimited.last_stats.checks
    assert unlimited.last_stats.stopped == "" and needed > 10
    for budget in (0, 3, needed // 4, needed - 1):
        xy, processor, counted = process(checker, name, raw_xy, max_checks=budget)
        stats = processor.last_stats
        assert stats.checks <= budget and stats.stopped == "max_checks"
        if counted is not None:              # the si's own count: the budget plus the input's validation
            assert counted == stats.checks + stats.input_checks
        assert polyline_length(xy) <= polyline_length(raw_xy) + 1e-9
        assert np.array_equal(xy[0], raw_xy[0]) and np.array_equal(xy[-1], raw_xy[-1])
        assert WORLD.path_free(xy) or checker == "discrete"    # discrete: valid at its resolution (valid_own)
        assert np.array_equal(process(checker, name, raw_xy, max_checks=budget)[0], xy)   # deterministic
    xy, processor, _ = process(checker, name, raw_xy, max_checks=needed)
    assert np.array_equal(xy, full) and processor.last_stats.stopped == ""
    xy, processor, _ = process(checker, name, raw_xy, max_checks=10**9, max_time=1e9)
    assert np.array_equal(xy, full) and processor.last_stats.stopped == ""
    xy, processor, _ = process(checker, name, raw_xy, max_time=0.0)
    assert np.array_equal(xy, raw_xy) and processor.last_stats.stopped == "max_time"
    assert processor.last_stats.checks == 0


def test_taut_dropin_reports_its_stop_in_last_stats(raw_xy):
    _, processor, _ = process("discrete", "TautDropIn", raw_xy, max_calls=5)
    # beyond the budget: the input's states, and its motions (it stopped before any shortcut: the input is the result)
    beyond = len(raw_xy) + processor.last_stats.extras.phase_calls.get("input motions", 0)
    assert processor.last_stats.stopped == "max_calls" and processor.last_stats.validity_calls <= 5 + beyond
    with pytest.warns(DeprecationWarning, match="max_calls"):
        _, old, _ = process("discrete", "TautDropIn", raw_xy, max_checks=5)     # its name before 0.2
    assert old.last_stats.stopped == "max_calls"
    assert old.last_stats.validity_calls == processor.last_stats.validity_calls
    _, processor, _ = process("discrete", "TautDropIn", raw_xy)
    assert processor.last_stats.stopped == ""


@pytest.mark.parametrize("name", BUDGETED + ["TautDropIn"])
@pytest.mark.parametrize("options", [dict(count=-1), dict(count=2.5), dict(count=float("nan")),
                                     dict(max_time=-0.5), dict(max_time=float("nan")), dict(max_time="1")])
def test_post_processors_reject_bad_budgets(name, options):
    si = WORLD.simple_setup().getSpaceInformation()
    cls = POST_PROCESSORS[name]
    unit = next(u for u in cls.budgets if u != "max_time")      # max_checks, or TautDropIn's max_calls
    options = {unit if key == "count" else key: value for key, value in options.items()}
    with pytest.raises(ParameterError, match=f"{unit}|max_time"):
        cls(si, **options)
