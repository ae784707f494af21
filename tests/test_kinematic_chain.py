"""OMPL's KinematicChainBenchmark as ``--robot chain N``: the horn, the demo's segment test, the query, the bench."""

import math

import numpy as np
import pytest
import shapely
from ompl import base as ob

from ptr_ompl.adapters.spaces import state_writer
from ptr_ompl.benchmark import run_benchmark
from ptr_ompl.benchmark.records import PathRecord
from ptr_ompl.errors import ParameterError
from ptr_ompl.robots import make_robot, registry
from ptr_ompl.robots.kinematic_chain import (
    MAX_LINKS,
    KinematicChain,
    chain_segments,
    horn_environment,
    segments_cross,
)

N = 10
LEFT = math.pi - 0.001                            # the goal's base heading: the chain stretched out to the left


@pytest.fixture(scope="module")
def chain():
    return KinematicChain(N)


def verdict(scene, values):
    """The scene's state test on one hand-made state, through an OMPL state of its space."""
    space = scene.make_space()
    state = ob.SpaceInformation(space).allocState()
    state_writer(space)(state, values)
    return scene.make_state_test()(state)


def test_the_horn_is_the_demos_two_walls_about_the_curled_chain():
    # written out from the demo's description: w = 1/N, eps = log(N)/N, wall k along k pi / N
    w, eps = 1 / N, math.log(N) / N
    horn = horn_environment(N)
    assert horn.shape == (2 * (N - 1), 4)
    for wall, (y0, scale) in enumerate(((-eps, w * (1 + math.pi * eps)), (eps, w * (1 - math.pi * eps)))):
        segments = horn[wall * (N - 1):(wall + 1) * (N - 1)]
        assert segments[0, :2].tolist() == pytest.approx([w, y0])
        assert np.allclose(segments[1:, :2], segments[:-1, 2:])                 # a polyline
        step = segments[:, 2:] - segments[:, :2]
        assert np.allclose(np.hypot(*step.T), scale)
        assert np.allclose(np.arctan2(step[:, 1], step[:, 0]), np.arange(1, N) * math.pi / N)


def test_the_demos_segment_test_on_hand_made_pairs():
    def cross(a, b):
        return bool(segments_cross(np.array(a, dtype=float), np.array(b, dtype=float)))

    assert cross((0, 0, 1, 1), (0, 1, 1, 0))                   # an X
    assert not cross((0, 0, 1, 0), (2, -1, 2, 1))              # apart
    assert not cross((0, 0, 2, 0), (1, 0, 3, 0))               # collinear and overlapping: parallel never cross
    assert not cross((0, 0, 1, 0), (1, 0, 1, 1))               # neighbours sharing a joint
    # a touch at a segment's end: the demo's tolerances count its end on the other, not its start
    assert cross((0, 0, 1, 0), (1, -1, 1, 1))
    assert not cross((0, 0, 1, 0), (0, -1, 0, 1))


def test_a_link_through_a_horn_wall_and_a_chain_crossing_itself_are_invalid(chain):
    cases = {
        "straight right": [0.0] * N,                            # through the outer wall
        "loop on the left": [LEFT, 2.5, 2.5, 2.5] + [0.0] * (N - 4),
        "goal": list(chain.start_goal()[1]),
        "start": list(chain.start_goal()[0]),
    }
    horn = shapely.MultiLineString([seg.reshape(2, 2) for seg in chain.environment])
    expected = {}
    for label, q in cases.items():
        segments = chain_segments(np.array(q), chain.link_length)
        line = shapely.LineString(np.vstack([segments[:, :2], segments[-1:, 2:]]))
        # the answer from GEOS, independently: a chain that crosses the horn or itself (no touching here)
        expected[label] = not line.intersects(horn) and line.is_simple
    assert expected == {"straight right": False, "loop on the left": False, "goal": True, "start": True}
    assert {label: verdict(chain, q) for label, q in cases.items()} == expected
    # each invalid case has its own cause: the loop stays clear of the horn, the straight chain is simple
    loop = chain_segments(np.array(cases["loop on the left"]), chain.link_length)
    assert not shapely.LineString(np.vstack([loop[:, :2], loop[-1:, 2:]])).intersects(horn)
    assert shapely.LineString(chain_segments(np.zeros(N), chain.link_length)[:, :2]).is_simple


def test_a_link_folded_back_onto_its_neighbour_is_valid_as_in_the_demo(chain):
    # parallel segments never cross in the demo's test: the last link folded back onto the one before passes
    folded = [LEFT] + [0.0] * (N - 2) + [-math.pi]
    assert verdict(chain, folded)
    segments = chain_segments(np.array(folded), chain.link_length)
    assert np.allclose(segments[N - 1, 2:], segments[N - 2, :2], atol=1e-12)    # the tip is back on joint N - 2


def test_the_state_test_agrees_with_geos_and_the_batch_test(chain):
    rng = np.random.default_rng(5)
    start = np.array(chain.start_goal()[0])
    rows = np.vstack([rng.uniform(-math.pi, math.pi, (150, N)), start + rng.normal(0.0, 0.15, (150, N))])
    rows = np.mod(rows + math.pi, 2 * math.pi) - math.pi
    horn = shapely.MultiLineString([seg.reshape(2, 2) for seg in chain.environment])
    causes = set()
    for q in rows:
        segments = chain_segments(q, chain.link_length)
        line = shapely.LineString(np.vstack([segments[:, :2], segments[-1:, 2:]]))
        if _touching(segments, chain.environment) < 1e-9:
            continue               # a touch: where GEOS's rule and the demo's tolerances may part
        assert verdict(chain, q) == (not line.intersects(horn) and line.is_simple)
        causes.add((line.intersects(horn), line.is_simple))
    assert causes == {(False, True), (True, True), (False, False), (True, False)}     # every case occurs
    assert chain.valid_rows(rows).tolist() == [verdict(chain, q) for q in rows]


def _touching(segments, horn):
    """How near an end of one segment comes to another (non-neighbours, and the chain against the horn).

    Two segments that do not cross are nearest at an end of one of them, and two that cross away
    from their ends keep every end away from the other: only a small value here is a touch.
    """
    lines = [shapely.LineString(s.reshape(2, 2)) for s in segments]
    walls = [shapely.LineString(s.reshape(2, 2)) for s in horn]
    pairs = [(lines[i], lines[j]) for i in range(len(lines)) for j in range(i + 2, len(lines))]
    pairs += [(line, wall) for line in lines for wall in walls]
    return min(min(a.distance(shapely.Point(p)) for p in b.coords) for x, y in pairs for a, b in ((x, y), (y, x)))


def test_the_scene_describes_itself_and_its_query(chain):
    space = chain.make_space()
    assert isinstance(space, ob.CompoundStateSpace) and space.getSubspaceCount() == N
    assert space is not chain.make_space()
    assert chain.kind == "chain 10" and chain.units == "rad" and chain.planner_range is None
    assert not chain.map_lengths and "KinematicChainBenchmark" in chain.space_name
    start, goal = chain.start_goal()
    assert start == (0.0,) + (math.pi / N,) * (N - 1) and goal == (math.pi - 0.001,) + (0.0,) * (N - 1)
    assert chain.valid_rows(np.array([start, goal])).all()
    assert chain.tip_xy(np.array([goal])) == pytest.approx(np.array([[-math.cos(0.001), math.sin(0.001)]]))
    # the straight joint-space motion from start to goal collides (OMPL's own check, default resolution)
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(chain.make_state_test())
    si.setup()
    a, b, write = si.allocState(), si.allocState(), state_writer(space)
    write(a, start)
    write(b, goal)
    assert si.isValid(a) and si.isValid(b) and not si.checkMotion(a, b)


def test_a_python_distance_does_not_reach_ompl():
    # why the scene plans with the compound's distance, not the demo's: OMPL's C++ ignores the override
    class Overridden(ob.CompoundStateSpace):
        def distance(self, a, b):
            return 42.0

    space = Overridden()
    for _ in range(3):
        space.addSubspace(ob.SO2StateSpace(), 1.0)
    space.lock()
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(lambda state: True)
    si.setup()
    a, b = si.allocState(), si.allocState()
    state_writer(space)(a, (0.0, 0.0, 0.0))
    state_writer(space)(b, (0.5, 0.0, -0.25))
    assert space.distance(a, b) == 42.0 and si.distance(a, b) == pytest.approx(0.75)


@pytest.mark.parametrize("args, fragment", [
    (["chain"], "one argument N"),
    (["chain", "1"], "N '1' must be an integer from 2"),
    (["chain", str(MAX_LINKS + 1)], f"from 2 to {MAX_LINKS}"),
    (["chain", "ten"], "N 'ten'"),
    (["chain", "10", "20"], "got 2"),
])
def test_bad_arguments_raise_one_clear_line(args, fragment):
    with pytest.raises(ParameterError) as caught:
        make_robot(None, args)
    assert fragment in str(caught.value) and "\n" not in str(caught.value)
    assert not registry.needs_map(["chain"])


def test_the_bench_runs_the_chain_and_records_every_method():
    methods = ("PTR", "simplifyMax", "TautDropIn")
    result = run_benchmark(maps=None, trials=1, seed=0, methods=methods, robot="chain 10", planner="RRTConnect",
                           time_limit=60.0)
    assert result["config"]["robot"] == "chain 10" and list(result["maps"]) == ["chain"]
    run = result["maps"]["chain"]["runs"][0]
    assert run.solved
    for name in methods:
        record = run.methods[name]
        assert isinstance(record, PathRecord), record
        assert record.valid_own and record.validity_calls > 0
        assert record.length <= run.raw.length + 1e-9
        assert record.collides_10x in (True, False)
