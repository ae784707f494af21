"""TautDropIn (ptr_ompl.dropin, ptr_ompl.dropin_ompl): properties through ``si``, never the polygon fast path.

Worlds: a wall with a door across the middle (so the start-goal segment is
blocked in most draws) plus random boxes; generated raster mazes with a
pixel checker as in OMPL's Point2DPlanning.py; SE(2) with a box footprint;
R^3. Checkers: the map's exact motion validator and OMPL's discrete one.
"""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from ptr_ompl import ParameterError, PathError, PolygonMap, path_from_array, path_to_array
from ptr_ompl.adapters import CountingValidityChecker
from ptr_ompl.algorithms import Budget, DropInCounts, Stats
from ptr_ompl.algorithms.taut_dropin import METRIC, NONMETRIC, Schedule, Shortcutter, taut_dropin
from ptr_ompl.algorithms.taut_dropin.path import Segment, SegmentPath
from ptr_ompl.algorithms.taut_dropin.standoff import line_distance, standoff_backoff
from ptr_ompl.algorithms.taut_dropin.walk import DiscreteWalker, bisection_order
from ptr_ompl.maps.raster import maze_grid
from ptr_ompl.postprocessors import POST_PROCESSORS, TautDropIn
from worlds import bounded_si, discrete_space_information, path_valid

ou.setLogLevel(ou.LogLevel.LOG_NONE)

SETTINGS = settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                          HealthCheck.filter_too_much])


# -- worlds ---------------------------------------------------------------------------------------------

@st.composite
def door_worlds(draw, size=100.0):
    """A wall with a door across x = size/2, random boxes, start left and goal right of it."""
    door = draw(st.floats(10.0, size - 25.0))
    width = draw(st.floats(6.0, 15.0))
    obstacles = [[(45, 0), (55, 0), (55, door), (45, door)],
                 [(45, door + width), (55, door + width), (55, size), (45, size)]]
    for _ in range(draw(st.integers(0, 5))):
        x, y = draw(st.floats(0, size - 10)), draw(st.floats(0, size - 10))
        w, h = draw(st.floats(2, 12)), draw(st.floats(2, 12))
        w, h = min(w, size - x), min(h, size - y)
        obstacles.append([(x, y), (x + w, y), (x + w, y + h), (x, y + h)])
    start = (draw(st.floats(3, 20)), draw(st.floats(3, size - 3)))
    goal = (draw(st.floats(80, size - 3)), draw(st.floats(3, size - 3)))

    def clear(box, margin=1.0):
        (x0, y0), (x1, y1) = box[0], box[2]
        return not any(x0 - margin <= px <= x1 + margin and y0 - margin <= py <= y1 + margin for px, py in (start, goal))

    return PolygonMap(size, size, obstacles[:2] + [b for b in obstacles[2:] if clear(b)], start, goal, step=5.0,
                      name="door")


def plan(si, start, goal, seed, time_limit=0.5):
    """An RRT path (as the input a user would post-process) on ``si``; None if none was found."""
    ou.RNG.setSeed(seed)
    ss = og.SimpleSetup(si)
    a, b = si.allocState(), si.allocState()
    for k, v in enumerate(start):
        a[k] = v
    for k, v in enumerate(goal):
        b[k] = v
    ss.setStartAndGoalStates(a, b)
    planner = og.RRT(si)
    planner.setRange(0.05 * si.getMaximumExtent())
    ss.setPlanner(planner)
    ss.solve(time_limit)
    if not ss.haveExactSolutionPath():
        return None
    return og.PathGeometric(ss.getSolutionPath())


def exact_si(world):
    return world.simple_setup().getSpaceInformation()


CHECKERS = {"exact": exact_si, "discrete": lambda world: discrete_space_information(world, 0.01)}


def check_result(si, path, processor=None):
    """``processor`` (default ``TautDropIn(si)``) on ``path`` in place, then the properties: valid under
    si's own checker, not longer, start and goal kept exactly; and its count: the validity calls it
    reports are the calls si's checker saw (counted around it), every one in a phase of its work."""
    before = og.PathGeometric(path)
    processor = TautDropIn(si) if processor is None else processor
    original = si.getStateValidityChecker()
    counter = CountingValidityChecker(si, original.isValid)
    si.setStateValidityChecker(counter)
    try:
        processor.shorten(path)
    finally:
        si.setStateValidityChecker(original)
    xy0 = path_to_array(before)
    xy1 = path_to_array(path)
    assert path_valid(si, path)
    assert path.length() <= before.length() + 1e-9
    assert np.array_equal(xy1[0], xy0[0]) and np.array_equal(xy1[-1], xy0[-1])
    stats = processor.last_stats
    assert stats.validity_calls == counter.calls >= before.getStateCount()     # the input's states at least
    assert sum(stats.extras.phase_calls.values()) == stats.validity_calls


# -- the pure parts ----------------------------------------------------------------------------------------

def test_bisection_order_is_ompls():
    # OMPL's DiscreteMotionValidator: a queue of halves, the middle of each first
    assert bisection_order(1) == []
    assert bisection_order(2) == [1]
    assert bisection_order(8) == [4, 2, 6, 1, 3, 5, 7]
    for nd in range(1, 40):
        assert sorted(bisection_order(nd)) == list(range(1, nd))


def test_line_distance_and_standoff_backoff():
    assert line_distance((0.0, 1.0), (0.0, 0.0), (2.0, 0.0), math.dist) == pytest.approx(1.0)
    assert line_distance((5.0, -3.0), (0.0, 0.0), (2.0, 0.0), math.dist) == pytest.approx(3.0)   # the line, not the segment
    assert line_distance((1.0, 1.0), (0.0, 0.0), (0.0, 0.0), math.dist) == pytest.approx(math.sqrt(2))
    # lines through the origin to (10, 10 - m): the blocked state (10, 11) gets ~0.7 farther per back-off
    lines = lambda m: None if m > 5 else line_distance((10.0, 11.0), (0.0, 0.0), (10.0, 10.0 - m), math.dist)
    assert standoff_backoff(None, lines, 1.0, 1) == 2
    assert standoff_backoff(None, lines, 0.1, 1) == 1           # never less than the margin
    assert standoff_backoff(None, lines, 100.0, 1) == 1         # out of back-offs: the margin


def test_pure_on_a_corridor():
    wall = lambda p: not (4.0 < p[0] < 6.0 and p[1] < 8.0)          # a wall from below
    seen = []

    def free(p):
        seen.append(p)
        return wall(p)

    lin = lambda a, b, t: (a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t)
    count = lambda a, b: max(1, math.ceil(math.dist(a, b) / 0.1))
    pts = [(1.0, 1.0), (1.0, 9.0), (5.0, 9.5), (9.0, 9.0), (9.0, 1.0)]
    stats, budget = Stats(), Budget(unit="max_calls")
    out = taut_dropin(pts, free, lin, math.dist, count, key=lambda s: s, stats=stats, budget=budget)
    assert out[0] is pts[0] and out[-1] is pts[-1]
    length = lambda q: sum(math.dist(q[i], q[i + 1]) for i in range(len(q) - 1))
    assert length(out) < length(pts)
    for a, b in zip(out[:-1], out[1:]):
        n = count(a, b)
        assert all(wall(lin(a, b, j / n)) for j in range(n + 1))
    # every call counted, once, in the stats and the budget; the input's states first, one call each;
    # no state asked twice (the cache); the phases add up; a pass for the jumps and one per corner sweep
    assert stats.validity_calls == len(seen) == budget.used and budget.stopped == ""
    assert seen[:len(pts)] == pts and len(set(seen)) == len(seen)
    extras = stats.extras
    assert isinstance(extras, DropInCounts) and not extras.fallback and extras.cuts > 0
    assert sum(extras.phase_calls.values()) == stats.validity_calls
    assert stats.passes == 1 + extras.sweeps and extras.sweeps >= 1
    assert stats.checks > extras.blocked > 0


def _lin(a, b, t):
    return (a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t)


def test_a_valid_input_is_not_refused_when_a_piece_of_it_walks_other_states():
    # The input's motions are valid on their own grid states, but any other motion is walked on states of
    # its own (here: off the integers) and the 'wires' between the input's grid states block it. Step 2 (the
    # greedy jumps) lands mid-segment (the disc stops the jump from P0 beyond (4, 0)), where neither a jump nor the
    # piece to the next grid state passes: it used to raise 'segment 12 -> 13 of the input is blocked'
    # (found on an R^3 RRT path, hypothesis seed 1779 of test_r3_slab_with_hole, where a piece's
    # validSegmentCount rounded up past the motion's own spacing).
    p0, p1, p2 = (0.0, 10.0), (0.0, 0.0), (10.0, 0.0)
    inputs = {frozenset((p0, p1)), frozenset((p1, p2))}

    def free(p):
        if p[1] == 0.0 and 0.0 < p[0] < 10.0 and p[0] != round(p[0]):
            return False
        return math.dist(p, (6.0, 3.0)) > 2.5

    def count(a, b):
        d = math.dist(a, b)
        return math.ceil(d) if frozenset((a, b)) in inputs else 2 * math.ceil(d) + 1

    pts = [p0, p1, p2]
    for a, b in zip(pts[:-1], pts[1:]):                     # the input is valid under this checker
        assert all(free(_lin(a, b, j / count(a, b))) for j in range(count(a, b) + 1))
    out = taut_dropin(pts, free, _lin, math.dist, count, key=lambda s: s)
    for a, b in zip(out[:-1], out[1:]):
        assert all(free(_lin(a, b, j / count(a, b))) for j in range(count(a, b) + 1))
    assert out[0] is p0 and out[-1] is p2
    with pytest.raises(ValueError, match="of the input is blocked"):      # a truly colliding one still raises
        taut_dropin(pts, lambda p: not 4.0 < p[0] < 6.0, _lin, math.dist,
                    lambda a, b: max(1, math.ceil(math.dist(a, b) / 0.1)), key=lambda s: s)


def test_farthest_first_probe_pays_for_one_free_motion():
    # open space: the goal is the first probe tested from the start, so the jump costs the input
    # states plus the one motion start -> goal (an ascending gallop also paid for 2, 4, 8 states ahead)
    count = lambda a, b: max(1, math.ceil(math.dist(a, b) / 0.5))
    pts = [(1.0 + i, 5.0 + (-1) ** i) for i in range(9)]
    stats = Stats()
    out = taut_dropin(pts, lambda p: True, _lin, math.dist, count, key=lambda s: s, stats=stats)
    assert out == [pts[0], pts[-1]]
    assert stats.validity_calls <= len(pts) + count(pts[0], pts[-1])


def test_min_gain_leaves_corners_that_cannot_pay():
    free = lambda p: not (4.0 < p[0] < 6.0 and p[1] < 8.0)
    count = lambda a, b: max(1, math.ceil(math.dist(a, b) / 0.1))
    pts = [(1.0, 1.0), (1.0, 9.0), (5.0, 9.5), (9.0, 9.0), (9.0, 1.0)]
    gallop = taut_dropin(pts, free, _lin, math.dist, count, key=lambda s: s,
                         schedule=dataclasses.replace(METRIC, max_sweeps=0))
    stats = Stats()
    lazy = taut_dropin(pts, free, _lin, math.dist, count, key=lambda s: s,
                       schedule=dataclasses.replace(METRIC, min_gain=1.0), stats=stats)
    assert stats.extras.cuts == 0 and lazy == gallop
    stats = Stats()
    taut_dropin(pts, free, _lin, math.dist, count, key=lambda s: s, schedule=dataclasses.replace(METRIC, min_gain=0.0),
                stats=stats)
    assert stats.extras.cuts > 0


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 10_000))
def test_the_walks_inlined_line_probes_are_interpolates(seed):
    """DiscreteWalker(linear=True, key=tuple) computes a 2-value motion's probes itself: the same states, answers,
    calls, hits and blocked fractions as through interpolate, on random motions and obstacles."""
    rng = np.random.default_rng(seed)
    boxes = rng.uniform(0.0, 10.0, size=(3, 2))
    free = lambda p: not any(x <= p[0] <= x + 1.5 and y <= p[1] <= y + 1.5 for x, y in boxes)
    count = lambda a, b: max(1, math.ceil(math.dist(a, b) / 0.07))
    motions = [tuple(map(tuple, rng.uniform(0.0, 10.0, size=(2, 2)).tolist())) for _ in range(20)]
    results = []
    for linear in (True, False):
        seen = []
        walker = DiscreteWalker(lambda x: seen.append(x) or free(x), _lin, count, key=tuple, linear=linear)
        answers = [walker.motion(a, b) for a, b in motions] + [walker.motion(b, a) for a, b in motions]
        results.append((answers, seen, walker.stats.validity_calls, walker.counts.cache_hits, walker.counts.blocked))
    assert results[0] == results[1]


def test_a_next_round_runs_only_where_the_cuts_had_not_converged():
    # A zig-zag beside a wall. With one corner sweep allowed, the sweep still gains much when it is stopped:
    # the cuts have not converged, so steps 2-4 run again over the cut path (jumps over its grid states,
    # then cuts): shorter, valid, and that round's jumps are the gate's fallback. A round_gain above what the
    # sweep gained, or rounds=1, runs none and returns the one-round path; a space without cuts runs none.
    free = lambda p: not (4.0 < p[0] < 6.0 and p[1] < 8.0)
    count = lambda a, b: max(1, math.ceil(math.dist(a, b) / 0.1))
    pts = [(1.0, 1.0), (2.0, 5.0), (1.0, 9.0), (3.0, 8.5), (5.0, 9.5), (7.0, 8.5), (9.0, 9.0), (8.0, 5.0),
           (9.0, 1.0)]
    length = lambda q: sum(math.dist(q[i], q[i + 1]) for i in range(len(q) - 1))
    one_sweep = dataclasses.replace(METRIC, max_sweeps=1, long_tests=0)
    runs = {}
    for name, schedule in {"two": one_sweep, "gated": dataclasses.replace(one_sweep, round_gain=0.99),
                           "one": dataclasses.replace(one_sweep, rounds=1)}.items():
        stats = Stats()
        runs[name] = (taut_dropin(pts, free, _lin, math.dist, count, key=lambda s: s, schedule=schedule,
                                  stats=stats), stats)
    out, stats = runs["two"]
    assert stats.extras.rounds == 1 and not stats.extras.fallback
    assert length(out) < length(runs["one"][0]) - 1e-6
    for a, b in zip(out[:-1], out[1:]):
        assert all(free(_lin(a, b, j / count(a, b))) for j in range(count(a, b) + 1))
    assert sum(stats.extras.phase_calls.values()) == stats.validity_calls
    for name in ("gated", "one"):
        assert runs[name][1].extras.rounds == 0 and runs[name][0] == runs["one"][0]
    stats = Stats()
    taut_dropin(pts, free, _lin, math.dist, count, key=lambda s: s, stats=stats,
                schedule=dataclasses.replace(METRIC, max_sweeps=0, rounds=2))
    assert stats.extras.rounds == 0


def test_long_shortcuts_largest_saving_first_within_the_budget():
    count = lambda a, b: max(1, math.ceil(math.dist(a, b)))
    wall = lambda p: not (4.0 < p[0] < 6.0 and p[1] < 5.0)       # blocks the bottom line only

    def run(free, tests):
        pts = [(0.0, 9.0), (0.0, 0.0), (10.0, 0.0), (10.0, 9.0), (12.0, 9.0)]
        walker = DiscreteWalker(free, _lin, count, key=lambda s: s)
        shortcutter = Shortcutter(pts, walker, math.dist, dataclasses.replace(METRIC, long_tests=tests))
        taken = shortcutter.long_shortcuts()                   # step 4 alone, on the input
        path = shortcutter.path
        assert len(path.segs) == len(path) - 1
        assert all(s.x == a and s.y == b for s, a, b in zip(path.segs, path.states, path.states[1:]))
        return path.states, taken, walker.stats

    path, taken, _ = run(lambda p: True, 5)
    assert taken == 1 and path == [(0.0, 9.0), (12.0, 9.0)]        # the largest saving is the whole detour
    path, taken, stats = run(wall, 0)
    assert taken == 0 and stats.validity_calls == 0
    path, taken, _ = run(wall, 1)                                    # (0, 9) -> (12, 9) is free: the same
    assert path == [(0.0, 9.0), (12.0, 9.0)]


def test_every_segment_lies_on_a_tested_motion_between_its_grid_states():
    # the path's own structure after all five steps: segment k carries states[k] -> states[k + 1], both grid
    # states of the motion it lies on (the final gate walks such pieces on that motion's own states)
    free = lambda p: not (4.0 < p[0] < 6.0 and p[1] < 8.0) and not (7.0 < p[0] < 8.0 and p[1] > 9.6)
    count = lambda a, b: max(1, math.ceil(math.dist(a, b) / 0.1))
    pts = [(1.0, 1.0), (1.0, 9.0), (5.0, 9.5), (7.5, 9.2), (9.0, 9.0), (9.0, 1.0)]
    shortcutter = Shortcutter(pts, DiscreteWalker(free, _lin, count, key=lambda s: s), math.dist)
    out = shortcutter.run()
    path = shortcutter.path
    assert out == path.states and len(path.segs) == len(path) - 1 and shortcutter.counts.cuts > 0
    assert any(not seg.whole for seg in path.segs)          # the cuts left pieces of motions in the path
    for seg, a, b in zip(path.segs, path.states, path.states[1:]):
        assert 0 <= seg.i0 < seg.i1 <= seg.n == count(seg.x, seg.y)
        for i, end in ((seg.i0, a), (seg.i1, b)):
            assert math.dist(end, _lin(seg.x, seg.y, i / seg.n)) < 1e-12


def test_a_cut_and_a_shortcut_keep_the_path_whole():
    count = lambda a, b: max(1, math.ceil(math.dist(a, b)))
    pts = [(0.0, 0.0), (0.0, 4.0), (4.0, 4.0), (4.0, 0.0)]
    path = SegmentPath.of_input(pts, count)
    p, q = path.segs[0].state(2, _lin), path.segs[1].state(2, _lin)
    assert path.cut(1, 2, p, q, Segment.motion(p, q, count)) == 2         # (0, 4) gives way to (0, 2), (2, 4)
    assert path.states == [(0.0, 0.0), (0.0, 2.0), (2.0, 4.0), (4.0, 4.0), (4.0, 0.0)]
    assert [(s.i0, s.i1, s.n) for s in path.segs] == [(0, 2, 4), (0, 3, 3), (2, 4, 4), (0, 4, 4)]
    path.shortcut(0, 3, Segment.motion(pts[0], pts[2], count))
    assert path.states == [(0.0, 0.0), (4.0, 4.0), (4.0, 0.0)] and len(path.segs) == 2 and path.segs[0].whole


@pytest.mark.parametrize("options", [dict(dense=-1), dict(margin=1.5), dict(known_slack=0), dict(cache=1),
                                     dict(standoff=-0.5), dict(tolerance=float("nan")), dict(min_gain=float("inf"))])
def test_a_schedule_refuses_bad_numbers(options):
    name = next(iter(options))
    with pytest.raises(ParameterError, match=f"Schedule.{name}"):
        Schedule(**options)
    with pytest.raises(ParameterError, match=f"Schedule.{name}"):
        dataclasses.replace(METRIC, **options)


def test_the_api_doc_gives_the_schedules_as_the_code_has_them():
    import re
    from pathlib import Path

    doc = (Path(__file__).resolve().parents[1] / "docs" / "api.md").read_text(encoding="utf-8")
    rows = dict((m[0], m[1:]) for m in re.findall(r"^\| `(\w+)` \| ([^|]+) \| ([^|]+) \|", doc, re.M))
    fields = [f.name for f in dataclasses.fields(Schedule)]
    assert set(fields) <= set(rows)
    for name in fields:
        for text, schedule in zip(rows[name], (METRIC, NONMETRIC)):
            value = getattr(schedule, name)
            assert (text.strip() == str(value)) if isinstance(value, bool) else float(text) == value, name


def test_the_budget_counts_every_validity_call():
    count = lambda a, b: max(1, math.ceil(math.dist(a, b) / 0.1))
    free = lambda p: not (4.0 < p[0] < 6.0 and p[1] < 8.0)
    pts = [(1.0, 1.0), (1.0, 9.0), (5.0, 9.5), (9.0, 9.0), (9.0, 1.0)]
    full = Stats()
    taut_dropin(pts, free, _lin, math.dist, count, key=lambda s: s, stats=full)
    needed = full.validity_calls - full.extras.phase_calls["gate"]     # the final gate runs whatever the budget
    for cap in (0, 10, 100, needed - 1, needed):
        stats, budget = Stats(), Budget(cap, unit="max_calls")
        out = taut_dropin(pts, free, _lin, math.dist, count, key=lambda s: s, stats=stats, budget=budget)
        for a, b in zip(out[:-1], out[1:]):
            assert all(free(_lin(a, b, j / count(a, b))) for j in range(count(a, b) + 1))
        assert budget.used == stats.validity_calls <= full.validity_calls
        assert stats.stopped == budget.stopped == ("" if cap == needed else "max_calls")
    assert out == taut_dropin(pts, free, _lin, math.dist, count, key=lambda s: s)
    with pytest.raises(ParameterError, match="max_calls"):
        taut_dropin(pts, free, _lin, math.dist, count, budget=Budget(10))          # a budget of motion checks
    with pytest.raises(ParameterError, match="recheck"):
        taut_dropin(pts, free, _lin, math.dist, count, recheck=0)


BOX = (5.0, 0.0, 15.0, 10.0)


def _box_free(p):
    x0, y0, x1, y1 = BOX
    return not (x0 < p[0] < x1 and y0 <= p[1] < y1) and 0 <= p[0] <= 20 and 0 <= p[1] <= 20


def _clips_box(a, b):
    """Whether the segment a-b enters the open box (Liang-Barsky): the exact test the samples approximate."""
    x0, y0, x1, y1 = BOX
    t0, t1 = 0.0, 1.0
    dx, dy = b[0] - a[0], b[1] - a[1]
    for p, q in ((-dx, a[0] - x0), (dx, x1 - a[0]), (-dy, a[1] - y0), (dy, y1 - a[1])):
        if p == 0:
            if q <= 0:
                return False
        elif p < 0:
            t0 = max(t0, q / p)
        else:
            t1 = min(t1, q / p)
    return t1 - t0 > 1e-9


def _box_detours(n, seed):
    """``n`` 5-point paths over a box (a validator step of 1), valid on a 50x finer walk."""
    import random
    rng = random.Random(seed)
    count = lambda a, b: max(1, math.ceil(math.dist(a, b)))
    paths = []
    while len(paths) < n:
        pts = [(rng.uniform(0.5, 4.5), rng.uniform(0.5, 9)), (rng.uniform(0.5, 6), rng.uniform(11, 19)),
               (rng.uniform(7, 13), rng.uniform(11, 19)), (rng.uniform(14, 19.5), rng.uniform(11, 19)),
               (rng.uniform(15.5, 19.5), rng.uniform(0.5, 9))]
        if all(_box_free(_lin(a, b, j / (50 * count(a, b)))) for a, b in zip(pts[:-1], pts[1:])
               for j in range(50 * count(a, b) + 1)):
            paths.append(pts)
    return paths, count


def test_standoff_keeps_cuts_off_the_corners_the_samples_miss():
    # around a box with a coarse step, tight cuts and jumps clip its corners between the checker's
    # samples; the standoff backs them off (measured here: 9/120 clipping results vs 41/120 without it)
    paths, count = _box_detours(120, seed=0)
    clipped = {}
    for standoff in (0.0, 0.5):
        clipped[standoff] = 0
        for pts in paths:
            out = taut_dropin(pts, _box_free, _lin, math.dist, count, key=lambda s: s,
                              schedule=dataclasses.replace(METRIC, standoff=standoff))
            assert all(_box_free(_lin(a, b, j / count(a, b))) for a, b in zip(out[:-1], out[1:])
                       for j in range(count(a, b) + 1))
            clipped[standoff] += any(_clips_box(a, b) for a, b in zip(out[:-1], out[1:]))
    assert clipped[0.5] <= 0.12 * len(paths)
    assert clipped[0.5] * 3 <= clipped[0.0]


# -- properties through si ---------------------------------------------------------------------------------

@pytest.mark.parametrize("checker", sorted(CHECKERS))
@SETTINGS
@given(world=door_worlds(), seed=st.integers(1, 10_000))
def test_door_worlds(checker, world, seed):
    si = CHECKERS[checker](world)
    path = plan(exact_si(world), world.start, world.goal, seed)      # planned exactly: valid for both
    assume(path is not None and path.getStateCount() >= 3)
    path = path_from_array(si, path_to_array(path))
    check_result(si, path)
    assert world.path_free(path_to_array(path)) or checker == "discrete"


def test_register_and_always_through_si():
    assert POST_PROCESSORS["TautDropIn"] is TautDropIn


def test_dropin_stats_is_a_deprecated_name_of_the_extras():
    si = bounded_si(ob.RealVectorStateSpace(2), 2, 10.0, lambda s: not (4.0 < s[0] < 6.0 and s[1] < 8.0))
    processor = TautDropIn(si)
    processor.shorten(path_from_array(si, [(1.0, 1.0), (1.0, 9.0), (9.0, 9.0), (9.0, 1.0)]))
    with pytest.warns(DeprecationWarning, match="last_stats"):
        extras = processor.dropin_stats
    assert extras is processor.last_stats.extras and extras.cache_hits > 0


@pytest.mark.parametrize("budget", [dict(max_calls=1), dict(max_calls=40), dict(max_time=0.0)])
def test_budgets_stop_early_and_stay_valid(budget):
    world = PolygonMap(100, 100, [[(45, 0), (55, 0), (55, 40), (45, 40)], [(45, 55), (55, 55), (55, 100), (45, 100)]],
                       (10, 10), (90, 90), step=5.0)
    si = discrete_space_information(world, 0.01)
    path = plan(exact_si(world), world.start, world.goal, 7)
    assert path is not None
    path = path_from_array(si, path_to_array(path))
    full = og.PathGeometric(path)
    unlimited = TautDropIn(si)
    unlimited.shorten(full)
    processor = TautDropIn(si, **budget)
    check_result(si, path, processor)
    assert processor.last_stats.stopped in ("max_calls", "max_time")
    # the search costs no more than the unlimited one's; stopped before any shortcut, the input is the result and
    # its motions are tested beyond the budget (a returned path's every motion is tested: issue 21, situation 4)
    extras = processor.last_stats.extras
    assert extras.phase_calls.get("input motions", 0) > 0 or processor.last_stats.changed
    assert processor.last_stats.validity_calls - extras.phase_calls.get("input motions", 0) <= (
        unlimited.last_stats.validity_calls)


def test_colliding_input_state_raises():
    world = PolygonMap(100, 100, [[(40, 0), (60, 0), (60, 100), (40, 100)]], (10, 50), (90, 50))
    si = discrete_space_information(world, 0.01)
    path = path_from_array(si, [(10, 50), (50, 50), (90, 50)])
    with pytest.raises(PathError):
        TautDropIn(si).shorten(path)


def test_colliding_input_segment_jumped_over_or_raised():
    # the segment (10, 50) -> (30, 80) crosses a box; the output either drops it or the call raises
    world = PolygonMap(100, 100, [[(15, 60), (25, 60), (25, 70), (15, 70)]], (10, 50), (90, 50))
    si = discrete_space_information(world, 0.01)
    path = path_from_array(si, [(10, 50), (30, 80), (60, 50), (90, 50)])
    before = og.PathGeometric(path)
    TautDropIn(si).shorten(path)                  # (10, 50) -> (60, 50) is free: the collision is jumped over
    assert path_valid(si, path) and path.length() < before.length()
    # a full-height wall: every way from start to goal crosses it, so the colliding segment is needed
    wall = PolygonMap(100, 100, [[(45, 0), (55, 0), (55, 100), (45, 100)]], (10, 50), (90, 50))
    si = discrete_space_information(wall, 0.01)
    path = path_from_array(si, [(10, 50), (30, 50), (70, 50), (90, 50)])
    with pytest.raises(PathError):
        TautDropIn(si).shorten(path)


# -- raster mazes with a pixel checker (as OMPL's Point2DPlanning.py) -----------------------------------------

def maze_si(free):
    h, w = free.shape
    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0, 0), bounds.setHigh(0, w), bounds.setLow(1, 0), bounds.setHigh(1, h)
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)

    def is_valid(state):
        x, y = int(state[0]), int(state[1])
        return 0 <= x < w and 0 <= y < h and bool(free[y, x])

    si.setStateValidityChecker(is_valid)
    si.setStateValidityCheckingResolution(1.0 / space.getMaximumExtent())
    si.setup()
    return si


@settings(max_examples=6, deadline=None)
@given(seed=st.integers(0, 10_000))
def test_raster_mazes(seed):
    free = ~maze_grid(4, corridor=12, wall=12, seed=seed)        # 108 px, the cells' centres at 18 + 24 k
    si = maze_si(free)
    c = 1.5 * 12
    goal = (free.shape[1] - c, free.shape[0] - c)
    path = plan(si, (c, c), goal, seed + 1, time_limit=1.0)
    assume(path is not None and path.getStateCount() >= 3)
    check_result(si, path)


def _states_of(path, dim):
    return [tuple(path.getState(i)[k] for k in range(dim)) for i in range(path.getStateCount())]


@settings(max_examples=4, deadline=None)
@given(seed=st.integers(0, 10_000))
def test_the_vector_route_is_the_ompl_route_bit_for_bit(seed):
    """On R^n TautDropIn runs the space's arithmetic in Python (adapters.spaces.VectorArithmetic): the same
    states, validity calls, cache hits and result, bit for bit, as through OMPL's interpolate and distance."""
    free = ~maze_grid(4, corridor=12, wall=12, seed=seed)
    si = maze_si(free)
    c = 1.5 * 12
    path = plan(si, (c, c), (free.shape[1] - c, free.shape[0] - c), seed + 1, time_limit=1.0)
    assume(path is not None and path.getStateCount() >= 3)
    results = []
    for route in ("vector", "ompl"):
        copy = og.PathGeometric(path)
        processor = TautDropIn(si)
        with pytest.MonkeyPatch.context() as patch:
            if route == "ompl":
                patch.setattr("ptr_ompl.postprocessors.dropin.vector_arithmetic", lambda si, states: None)
            processor.shorten(copy)
        stats = processor.last_stats
        results.append((_states_of(copy, 2), stats.validity_calls, stats.checks, stats.extras.cache_hits,
                        dict(stats.extras.phase_calls)))
    assert results[0] == results[1]


# -- other spaces ------------------------------------------------------------------------------------------------

BOXES = [(4.0, 0.0, 6.0, 4.0), (4.0, 5.5, 6.0, 10.0), (1.5, 6.0, 3.0, 7.5)]   # a wall with a door at y 4..5.5


def footprint_free(x, y, yaw, half_l=0.6, half_w=0.15):
    c, s = math.cos(yaw), math.sin(yaw)
    for u in (-half_l, 0.0, half_l):
        for v in (-half_w, half_w):
            px, py = x + c * u - s * v, y + s * u + c * v
            if not (0 <= px <= 10 and 0 <= py <= 10):
                return False
            if any(x0 <= px <= x1 and y0 <= py <= y1 for x0, y0, x1, y1 in BOXES):
                return False
    return True


def se2_si():
    return bounded_si(ob.SE2StateSpace(), 2, 10.0, lambda s: footprint_free(s.getX(), s.getY(), s.getYaw()),
                      resolution=0.005)


@settings(max_examples=5, deadline=None)
@given(seed=st.integers(1, 10_000))
def test_se2_box_footprint(seed):
    si = se2_si()
    ou.RNG.setSeed(seed)
    ss = og.SimpleSetup(si)
    a, b = si.allocState(), si.allocState()
    a.setXY(1.0, 1.0), a.setYaw(0.0)
    b.setXY(9.0, 9.0), b.setYaw(1.5)
    ss.setStartAndGoalStates(a, b)
    ss.setPlanner(og.RRTConnect(si))
    ss.solve(1.0)
    assume(ss.haveExactSolutionPath())
    path = og.PathGeometric(ss.getSolutionPath())
    path.interpolate(max(3, path.getStateCount()))
    assume(path.getStateCount() >= 3)
    before = og.PathGeometric(path)
    first = (before.getState(0).getX(), before.getState(0).getY(), before.getState(0).getYaw())
    last = before.getState(before.getStateCount() - 1)
    last = (last.getX(), last.getY(), last.getYaw())
    processor = TautDropIn(si)
    processor.shorten(path)
    assert path_valid(si, path)
    assert path.length() <= before.length() + 1e-9
    s0, s1 = path.getState(0), path.getState(path.getStateCount() - 1)
    assert (s0.getX(), s0.getY(), s0.getYaw()) == first and (s1.getX(), s1.getY(), s1.getYaw()) == last


def r3_si():
    # a slab at z in [0.45, 0.55] with a square hole
    return bounded_si(ob.RealVectorStateSpace(3), 3, 1.0,
                      lambda s: not (0.45 <= s[2] <= 0.55 and not (0.6 <= s[0] <= 0.8 and 0.6 <= s[1] <= 0.8)))


@settings(max_examples=5, deadline=None)
@given(seed=st.integers(1, 10_000))
def test_r3_slab_with_hole(seed):
    si = r3_si()
    path = plan(si, (0.1, 0.1, 0.1), (0.2, 0.1, 0.9), seed, time_limit=1.0)
    assume(path is not None and path.getStateCount() >= 3)
    check_result(si, path)


# -- PTR's lazy input validation (generic route) ------------------------------------------------------------------

def test_ptr_lazy_validation_same_result_fewer_calls():
    from ptr_ompl import PostTriangularRewiring
    from ptr_ompl.algorithms import post_triangular_rewiring

    world = PolygonMap(100, 100, [[(45, 0), (55, 0), (55, 40), (45, 40)], [(45, 55), (55, 55), (55, 100), (45, 100)]],
                       (10, 10), (90, 90), step=5.0)
    si = discrete_space_information(world, 0.01)
    xy = path_to_array(plan(exact_si(world), world.start, world.goal, 3))
    path = path_from_array(si, xy)
    states = path.getStates()
    expected = post_triangular_rewiring(list(range(len(states))),
                                        lambda i, j: si.checkMotion(states[i], states[j]))
    del states
    ptr = PostTriangularRewiring(si)
    ptr.shorten(path)
    assert np.array_equal(path_to_array(path), xy[expected])       # exactly Algorithms 1-2
    assert ptr.last_stats.input_checks <= path.getStateCount() - 1
    assert path_valid(si, path)


def test_ptr_lazy_validation_colliding_inputs():
    from ptr_ompl import PostTriangularRewiring

    world = PolygonMap(100, 100, [[(15, 60), (25, 60), (25, 70), (15, 70)]], (10, 50), (90, 50))
    si = discrete_space_information(world, 0.01)
    # a colliding state raises
    with pytest.raises(PathError):
        PostTriangularRewiring(si).shorten(path_from_array(si, [(10, 50), (20, 65), (90, 50)]))
    # a colliding segment that a shortcut replaces is dropped: the result is valid
    path = path_from_array(si, [(10, 50), (30, 80), (60, 50), (90, 50)])
    PostTriangularRewiring(si).shorten(path)
    assert path_valid(si, path)
    # a colliding segment the output keeps raises
    wall = PolygonMap(100, 100, [[(45, 0), (55, 0), (55, 100), (45, 100)]], (10, 50), (90, 50))
    si = discrete_space_information(wall, 0.01)
    with pytest.raises(PathError):
        PostTriangularRewiring(si).shorten(path_from_array(si, [(10, 50), (30, 50), (70, 50), (90, 50)]))


# -- the OMPL class's keywords and the spaces' own rules (issue 16, points 5 and 7) ---------------------------

@pytest.mark.parametrize("knob", [f.name for f in dataclasses.fields(Schedule)] + ["schedule", "safety", "rounds"])
def test_the_schedule_is_no_keyword_of_the_class(knob):
    si = bounded_si(ob.RealVectorStateSpace(2), 2, 10.0)
    with pytest.raises(TypeError):
        TautDropIn(si, **{knob: 1})


@pytest.mark.parametrize("recheck", [0, -1, 1.5, True, "2"])
def test_recheck_must_be_a_positive_integer(recheck):
    si = bounded_si(ob.RealVectorStateSpace(2), 2, 10.0)
    with pytest.raises(ParameterError, match="recheck"):
        TautDropIn(si, recheck=recheck)


def test_recheck_walks_accepted_motions_on_finer_states():
    world = PolygonMap(100, 100, [[(45, 0), (55, 0), (55, 40), (45, 40)], [(45, 55), (55, 55), (55, 100), (45, 100)]],
                       (10, 10), (90, 90), step=5.0)
    si = discrete_space_information(world, 0.01)
    raw = plan(exact_si(world), world.start, world.goal, 7)
    assert raw is not None
    plain, careful = TautDropIn(si), TautDropIn(si, recheck=4)
    for processor in (plain, careful):
        check_result(si, path_from_array(si, path_to_array(raw)), processor)
    assert careful.last_stats.validity_calls > plain.last_stats.validity_calls


def _car_si(kind):
    """A 20 x 20 yard with a wall (x in [9, 11], y < 14) for a point car in OMPL's Dubins or Reeds-Shepp space."""
    space = (ob.DubinsStateSpace if kind == "dubins" else ob.ReedsSheppStateSpace)(1.0)
    calls = [0]

    def free(state):
        calls[0] += 1
        return not (9.0 <= state.getX() <= 11.0 and state.getY() <= 14.0)

    si = bounded_si(space, 2, 20.0, free, resolution=0.005)
    return si, calls


@pytest.mark.parametrize("kind", ["dubins", "reeds"])
def test_car_spaces_walk_their_own_validators_states(kind):
    """si.setup() gives these spaces OMPL's Dubins / Reeds-Shepp motion validator, which walks the states the
    walker walks: no motion is checked twice (validator_motions 0), every call is in a phase, the result holds."""
    si, calls = _car_si(kind)
    ss = og.SimpleSetup(si)
    a, b = si.allocState(), si.allocState()
    a.setXY(2.0, 2.0)
    a.setYaw(0.0)
    b.setXY(18.0, 2.0)
    b.setYaw(0.0)
    ss.setStartAndGoalStates(a, b)
    ss.setPlanner(og.RRTConnect(si))
    ou.RNG.setSeed(3)
    ss.solve(5.0)
    assert ss.haveExactSolutionPath()
    path = og.PathGeometric(ss.getSolutionPath())
    before = og.PathGeometric(path)
    processor = TautDropIn(si)
    calls[0] = 0
    changed = processor.shorten(path)
    stats = processor.last_stats
    assert stats.extras.validator_motions == 0
    assert calls[0] == stats.validity_calls == sum(stats.extras.phase_calls.values())
    # the schedule follows the space: corner sweeps and the cache only where it is a metric space (Reeds-Shepp)
    metric = kind == "reeds"
    assert (stats.passes > 1) == (stats.extras.sweeps > 0) == (stats.extras.cache_hits > 0) == metric
    states = path.getStates()
    assert all(si.isValid(s) for s in states)
    assert all(si.checkMotion(states[i], states[i + 1]) for i in range(len(states) - 1))   # the path's direction
    assert path.length() <= before.length() + 1e-9
    first, last = before.getState(0), before.getState(before.getStateCount() - 1)
    assert (states[0].getX(), states[0].getY(), states[0].getYaw()) == (first.getX(), first.getY(), first.getYaw())
    assert (states[-1].getX(), states[-1].getY(), states[-1].getYaw()) == (last.getX(), last.getY(), last.getYaw())
    assert changed == (path.getStateCount() != before.getStateCount() or path.length() != before.length())


def test_the_nonmetric_schedule_drops_the_dear_steps():
    """Dubins is no metric space (Reeds-Shepp is one). The NONMETRIC schedule does without the dear steps:
    no corner sweeps or cuts, no cache (no hits though a key is given), fewer calls than the metric
    schedule even without its standoff, and another path."""
    from ptr_ompl.adapters.spaces import space_traits

    assert space_traits(_car_si("dubins")[0]).metric is False
    assert space_traits(_car_si("reeds")[0]).metric is True
    pts = [(0.0, 0.0), (4.0, 6.0), (8.0, 0.0), (12.0, 6.0)]
    count = lambda a, b: max(1, math.ceil(4 * math.dist(a, b)))
    free = lambda p: not (5.0 < p[0] < 7.0 and p[1] > 1.0)
    runs = {}
    for label, schedule in (("nonmetric", NONMETRIC), ("metric, standoff 0", dataclasses.replace(METRIC, standoff=0.0)),
                            ("metric", METRIC)):
        stats = Stats()
        out = taut_dropin(pts, free, _lin, math.dist, count, key=lambda s: s, schedule=schedule, stats=stats)
        for a, b in zip(out[:-1], out[1:]):
            assert all(free(_lin(a, b, j / count(a, b))) for j in range(count(a, b) + 1))
        runs[label] = out, stats
    out, stats = runs["nonmetric"]
    assert stats.extras.sweeps == stats.extras.cuts == stats.extras.cache_hits == 0 and stats.passes == 1
    metric = runs["metric, standoff 0"][1]
    assert metric.extras.cuts > 0 and metric.extras.cache_hits > 0
    assert stats.validity_calls < metric.validity_calls
    assert out != runs["metric"][0]


def _corridor_run(free, schedule=METRIC, count=None):
    """TautDropIn on test_pure_on_a_corridor's path with the checker ``free``: (result, first pass, stats, count)."""
    count = count or (lambda a, b: max(1, math.ceil(math.dist(a, b) / 0.1)))
    pts = [(1.0, 1.0), (1.0, 9.0), (5.0, 9.5), (9.0, 9.0), (9.0, 1.0)]
    stats = Stats()
    out = taut_dropin(pts, free, _lin, math.dist, count, key=lambda s: s, stats=stats, schedule=schedule)
    first = taut_dropin(pts, free, _lin, math.dist, count, key=lambda s: s,
                        schedule=dataclasses.replace(schedule, max_sweeps=0, long_tests=0))
    return out, first, stats, count


def _walks_free(out, free, count):
    return all(free(_lin(a, b, j / count(a, b))) for a, b in zip(out[:-1], out[1:]) for j in range(count(a, b) + 1))


def _states_before_the_gate(count=None):
    """The corridor's run on its wall alone: the states it tests, the ones tested before step 5, and its result."""
    seen = []

    def record(p):
        seen.append(p)
        return _CORRIDOR_WALL(p)

    out, _, stats, count = _corridor_run(record, count=count)
    before = stats.validity_calls - stats.extras.phase_calls["gate"]
    return seen[:before], seen[before:stats.validity_calls], out, count


_CORRIDOR_WALL = lambda p: not (4.0 < p[0] < 6.0 and p[1] < 8.0)        # noqa: E731


@pytest.mark.parametrize("which", [0, -1])
def test_the_final_gate_keeps_the_cuts_that_pass(which):
    """A planted checker refuses one state that only the final gate's walk of a late piece tests (its states are
    the motion's grid states up to rounding): the result keeps every other cut, shorter than the first pass
    (step 2's path) and valid. The old gate returned the first pass (22.6 against 17.4: checked)."""
    _, gate_states, unplanted, _ = _states_before_the_gate()
    assert gate_states                                   # the gate walks states of its own here
    planted = gate_states[which]
    free = lambda p: _CORRIDOR_WALL(p) and p != planted          # noqa: E731
    out, first, stats, count = _corridor_run(free)
    length = lambda q: sum(math.dist(q[i], q[i + 1]) for i in range(len(q) - 1))   # noqa: E731
    assert _walks_free(out, free, count) and out[0] == first[0] and out[-1] == first[-1]
    assert length(out) < length(first) - 1.0
    assert length(out) <= length(unplanted) + 1e-9
    assert stats.extras.gate_splits >= 1 and not stats.extras.fallback


def test_the_final_gate_gives_a_refused_step_back_to_the_first_pass():
    """Where a refused piece cannot be split (a segment count of at least 2 for one grid step, and a checker that
    refuses every state first tested in step 5), the gate gives the stretch back to step 2's path: valid, never
    longer than it."""
    count = lambda a, b: max(2, math.ceil(math.dist(a, b) / 0.1))          # noqa: E731
    before, gate_states, _, _ = _states_before_the_gate(count)
    known = set(before)
    assert gate_states and not known.issuperset(gate_states)
    free = lambda p: _CORRIDOR_WALL(p) and p in known                       # noqa: E731
    out, first, stats, _ = _corridor_run(free, count=count)
    length = lambda q: sum(math.dist(q[i], q[i + 1]) for i in range(len(q) - 1))   # noqa: E731
    assert stats.extras.gate_restores >= 1
    assert _walks_free(out, free, count)
    assert length(out) <= length(first) + 1e-9


def test_a_distance_without_the_triangle_inequality_never_lengthens():
    """Squared Euclidean distance: a straight jump over three collinear states is longer (4 > 1 + 1) than the
    states it replaces; the result is the input, unchanged, never a longer path."""
    pts = [(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (3.0, 1.0)]
    squared = lambda a, b: math.dist(a, b) ** 2
    count = lambda a, b: max(1, math.ceil(4 * math.dist(a, b)))
    stats = Stats()
    out = taut_dropin(pts, lambda p: True, _lin, squared, count, key=lambda s: s, stats=stats)
    assert sum(squared(p, q) for p, q in zip(out, out[1:])) <= sum(squared(p, q) for p, q in zip(pts, pts[1:]))
    assert out == pts and stats.extras.fallback
