"""Every registered post-processor through ``si``, never the polygon fast path (issue 9).

On generated worlds where something stands between start and goal, each
post-processor that takes a generic ``si`` must return a path that is no
longer than its input (in ``si.distance``), valid under the very checkers it
was given (every state ``si.isValid``, every segment ``si.checkMotion``),
with the start and goal states' values kept bit for bit, and ``rewire()``
must say whether the path changed; the same again on its own result (where
"unchanged" answers come from). A post-processor that needs a polygon map
must refuse such an ``si`` with :class:`~ptr_ompl.errors.StateSpaceError`.

The spaces and checkers:

* ``R2-si``: a generated polygon world behind the bench's ``--checker si``: the
  map's exact state test and an exact Python motion validator that is not a
  ``PolygonMotionValidator``, so the polygon fast path stays off;
* ``R2-discrete``: the map's state test behind OMPL's discrete motion
  validator at a coarse resolution (``COARSE``: about 2.8 map units a step);
* ``SE2-box``: the bench's ``--robot``: a box footprint tested exactly against
  the map, motions by OMPL's discrete validator, an RRTConnect path as input;
* ``R3``, ``R4``: :func:`worlds.slab_world`, a slab with a hole across the
  straight segment and balls off the route, behind OMPL's discrete validator.
"""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, assume, given, settings
from hypothesis import strategies as st
from ompl import base as ob
from ompl import util as ou

from ptr_ompl import POST_PROCESSORS, StateSpaceError
from ptr_ompl.adapters import polygon_validator_of, seed_ompl
from ptr_ompl.benchmark.setups import make_planner, make_setup, solve
from ptr_ompl.tools.worlds import discrete_space_information
from worlds import (NONTRIVIAL_SHARE, SHARE_SAMPLE, blocked_world, path_of_rows, path_rows, path_valid, sample,
                    slab_world)

ou.setLogLevel(ou.LogLevel.LOG_NONE)

POLYGON_ONLY = {"HomotopicShortestPath"}    # computed on the polygon map itself: refuses any other si
COARSE = 0.02               # R2-discrete: share of the map's extent (OMPL's default is 0.01)
ROBOT = (1.5, 0.6)          # SE2-box: W x H (half-diagonal 0.81: the start and goal keep 1.0 from the clutter)
PLAN_TIME = 1.0
RN_RESOLUTION = 0.01
LENGTH_TOLERANCE = 1e-9     # relative: the lengths are sums of the same si.distance calls
EXAMPLES = 12


class Case:
    """An ``si``, what keeps it alive, and a valid input path on it as rows (:func:`worlds.path_rows`)."""

    def __init__(self, kind, si, rows, owner=None):
        self.kind, self.si, self.rows, self.owner = kind, si, np.asarray(rows, dtype=float), owner
        # the bench's --checker si counts the checkMotion calls its Python motion validator answers
        self.validator = getattr(owner, "validator", None)

    def straight_free(self):
        """Whether ``si`` lets the start go straight to the goal (a 2-state path is then the answer)."""
        path = path_of_rows(self.si, self.rows[[0, -1]])
        free = path_valid(self.si, path)
        del path
        return free

    def __repr__(self):
        return f"Case({self.kind}, {len(self.rows)} states from {self.rows[0].tolist()} to {self.rows[-1].tolist()})"


def _seeded(build):
    return st.integers(0, 2**32 - 1).map(lambda seed: build(np.random.default_rng(seed)))


def r2_si_case(rng):
    world, points = blocked_world(rng)
    setup = make_setup(world, "si")
    return Case("R2-si", setup.si, points, setup)


def r2_discrete_case(rng):
    world, points = blocked_world(rng)
    return Case("R2-discrete", discrete_space_information(world, COARSE), points)


@st.composite
def se2_cases(draw):
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    world, _ = blocked_world(rng)
    setup = make_setup(world, "discrete", robot=ROBOT)
    si, ss = setup.si, setup.ss
    ends = []
    for xy in (world.start, world.goal):
        state = si.allocState()
        state.setXY(*xy)
        state.setYaw(float(rng.uniform(-math.pi, math.pi)))
        ends.append(state)
    assume(all(si.isValid(s) for s in ends))
    ss.setStartAndGoalStates(*ends)
    seed_ompl(int(rng.integers(0, 2**31)))
    ss.setPlanner(make_planner("RRTConnect", si, world.step))
    solve(ss, PLAN_TIME)
    assume(ss.haveExactSolutionPath())
    return Case("SE2-box", si, path_rows(si, ss.getSolutionPath()), setup)


def rn_case(rng, dim):
    world, points = slab_world(rng, dim)
    space = ob.RealVectorStateSpace(dim)
    space.setBounds(0.0, 1.0)
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(lambda s: world.is_free([s[k] for k in range(dim)]))
    si.setStateValidityCheckingResolution(RN_RESOLUTION)
    si.setup()
    return Case(f"R{dim}", si, points)


STRATEGIES = {
    "R2-si": _seeded(r2_si_case),
    "R2-discrete": _seeded(r2_discrete_case),
    "SE2-box": se2_cases(),
    "R3": _seeded(lambda rng: rn_case(rng, 3)),
    "R4": _seeded(lambda rng: rn_case(rng, 4)),
}


def check_post_processor(case, name):
    """Run ``name`` on a copy of the case's path, then on its own result, asserting the properties each time.

    The second call is where "nothing changed" answers come from (PTR's result
    is a fixpoint), so ``rewire()``'s return value is tested both ways.
    Returns the first result's rows (None for a polygon-only post-processor).
    """
    cls = POST_PROCESSORS[name]
    if name in POLYGON_ONLY:
        with pytest.raises(StateSpaceError, match="PolygonMap"):      # the message names what it needs
            cls(case.si)
        return None
    processor = cls(case.si)
    assert processor.world is None, f"{name}: took the polygon fast path on {case.kind}"
    after = check_rewire(case, name, processor, case.rows)
    check_rewire(case, name, processor, after)
    return after


def check_rewire(case, name, processor, before):
    """One ``processor.rewire`` on a path through ``before`` (rows): the properties; the result's rows."""
    si = case.si
    path = path_of_rows(si, before)
    length = path.length()
    checks = case.validator.checks if case.validator is not None else None
    changed = processor.rewire(path)
    if checks is not None:
        assert case.validator.checks > checks, f"{name} never asked si.checkMotion on {case.kind}"
    after = path_rows(si, path)
    assert path_valid(si, path), f"{name} left a path invalid under {case.kind}'s own checkers"
    assert path.length() <= length * (1 + LENGTH_TOLERANCE), f"{name} lengthened {length} to {path.length()}"
    # bit for bit: == on the floats (yaw included for SE(2)), not approx
    assert after[0].tolist() == before[0].tolist(), f"{name} moved the start"
    assert after[-1].tolist() == before[-1].tolist(), f"{name} moved the goal"
    same = after.shape == before.shape and np.array_equal(after, before)
    assert changed is (not same), f"{name}.rewire() returned {changed} but the path {'did not change' if same else 'changed'}"
    return after


@pytest.mark.parametrize("kind", sorted(STRATEGIES))
# no shrinking: a smaller seed is only another world, and each example costs a second or so
@settings(max_examples=EXAMPLES, deadline=None, phases=[Phase.explicit, Phase.reuse, Phase.generate],
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(data=st.data())
def test_every_post_processor_through_si(kind, data):
    case = data.draw(STRATEGIES[kind], label="case")
    si = case.si
    assert polygon_validator_of(si) is None                 # the polygon fast path is off for every processor
    assert path_valid(si, path_of_rows(si, case.rows)), "the generated input must be valid under its own si"
    blocked = not case.straight_free()
    for name in sorted(POST_PROCESSORS):
        after = check_post_processor(case, name)
        if after is not None and blocked:
            assert len(after) > 2, f"{name} went straight where {case.kind}'s checker forbids it"


@pytest.mark.parametrize("kind", sorted(STRATEGIES))
def test_generated_cases_are_hard(kind):
    # The properties above say little where the answer is the straight start-goal motion: in at least
    # NONTRIVIAL_SHARE of the drawn cases, si itself must forbid that motion.
    cases = sample(STRATEGIES[kind], SHARE_SAMPLE)
    blocked = sum(len(c.rows) > 2 and not c.straight_free() for c in cases)
    assert blocked >= NONTRIVIAL_SHARE * len(cases), f"{kind}: the straight motion is forbidden in {blocked}/{len(cases)}"


def test_polygon_only_post_processors_are_the_known_ones():
    # A new post-processor that refuses a generic si must be listed in POLYGON_ONLY (and say so cleanly).
    case = r2_si_case(np.random.default_rng(0))
    refused = set()
    for name, cls in POST_PROCESSORS.items():
        try:
            cls(case.si)
        except StateSpaceError:
            refused.add(name)
    assert refused == POLYGON_ONLY
