"""Every registered post-processor in six families of OMPL state spaces (issue 16, point 1).

Each family sits behind OMPL's default ``DiscreteMotionValidator`` with a
plain Python validity callable, and draws hard cases: obstacles stand in the
way, so that in most draws ``si.checkMotion(start, goal)`` is False
(:func:`test_generated_cases_are_hard` measures the share). The input is a
valid path (every state ``si.isValid``, every motion ``si.checkMotion`` in
the direction the path runs). On it, and again on its own result, every
post-processor must return a path valid under that ``si``, no longer by
``path.length()``, with the start and goal kept bit for bit, and ``shorten()``
must return whether the path changed (:func:`worlds.check_post_processor`).
A post-processor may instead refuse the space with ``StateSpaceError`` if the
message names a property the space truly lacks (``hasSymmetricDistance()``
and so on), leaving the path as it was.

The families:

* ``Rn``: R^2 to R^7 (the dimension is drawn), :func:`worlds.slab_world`: a
  slab with a hole off the straight segment, balls off the route;
* ``SE2``: the bench's ``--robot``, a 1.5 x 0.6 box footprint on a
  :func:`worlds.blocked_world` map, an RRTConnect path as input;
* ``SE3``: a rod (sample points along its axis) among balls;
* ``SO2-chain``: a planar chain of 3 to 6 links, one ``SO2StateSpace`` per
  joint in a compound, among discs; many motions cross the ±pi seam
  (:func:`test_chain_draws_cross_the_seam` measures it);
* ``Dubins`` and ``ReedsShepp``: a point car (``DubinsStateSpace(radius)``,
  ``ReedsSheppStateSpace(radius)``) among discs. Dubins is neither symmetric
  nor metric: the motion ``a -> b`` is another curve than ``b -> a``.

``SE3``, ``SO2-chain``, ``Dubins`` and ``ReedsShepp`` worlds are built the
same way (:func:`swept_world`): a winding route of states, then balls centred
on what the body sweeps along the motion start -> goal but clear of what it
sweeps along the route.
"""

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from ompl import base as ob
from ompl import util as ou

from ptr_ompl import POST_PROCESSORS, PathError, StateSpaceError
from ptr_ompl.adapters import seed_ompl
from ptr_ompl.adapters.spaces import state_reader, state_writer
from ptr_ompl.benchmark.setups import make_planner, make_setup, solve
from worlds import (POLYGON_ONLY, Case, blocked_world, check_every_post_processor, check_hard, path_of_rows, path_rows,
                    path_valid, property_settings, sample, seeded, slab_world)

ou.setLogLevel(ou.LogLevel.LOG_NONE)

EXAMPLES = 8                # per family; each example runs five post-processors twice
SHARE_SAMPLE = 20           # fixed draws per family for the share tests
SEAM_SHARE = 0.3            # SO2-chain: draws with at least one motion across the ±pi seam
ROBOT = (1.5, 0.6)          # SE2: W x H (half-diagonal 0.81: the start and goal keep 1.0 from the clutter)
PLAN_TIME = 1.0
RN_RESOLUTION = 0.01
RESOLUTION = 0.005          # swept worlds: share of the space's extent between two checked states
TAU = 2.0 * math.pi


def wrap(angle):
    """``angle`` in [-pi, pi) (OMPL refuses pi itself)."""
    value = (float(angle) + math.pi) % TAU - math.pi
    return -math.pi if value >= math.pi else value


# -- the families ------------------------------------------------------------------------------------------

def rn_case(rng, dim):
    world, points = slab_world(rng, dim)
    space = ob.RealVectorStateSpace(dim)
    space.setBounds(0.0, 1.0)
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(lambda s: world.is_free([s[k] for k in range(dim)]))
    si.setStateValidityCheckingResolution(RN_RESOLUTION)
    si.setup()
    return Case(f"R{dim}", si, points)


@st.composite
def rn_cases(draw):
    return rn_case(np.random.default_rng(draw(st.integers(0, 2**32 - 1))), draw(st.integers(2, 7)))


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
        state.setYaw(wrap(rng.uniform(-math.pi, math.pi)))
        ends.append(state)
    assume(all(si.isValid(s) for s in ends))
    ss.setStartAndGoalStates(*ends)
    seed_ompl(int(rng.integers(0, 2**31)))
    ss.setPlanner(make_planner("RRTConnect", si, world.step))
    solve(ss, PLAN_TIME)
    assume(ss.haveExactSolutionPath())
    return Case("SE2", si, path_rows(si, ss.getSolutionPath()), setup)


class Balls:
    """Balls (discs in the plane) in a workspace; a state is valid when in bounds and every point of its body
    lies outside every ball. ``body(values) -> (m, d)`` gives the body's sample points."""

    def __init__(self, space, body):
        self.space, self.body, self.read = space, body, state_reader(space)
        self.centres, self.radii = None, np.zeros(0)

    def is_valid(self, state):
        if not self.space.satisfiesBounds(state):
            return False
        if self.centres is None:
            return True
        points = self.body(self.read(state))
        gaps = ((points[:, None, :] - self.centres[None]) ** 2).sum(axis=2)
        return bool((gaps >= self.radii ** 2).all())


def _sweep(space, body, a, b, spacing, out):
    """The body's points at states along the motion a -> b, at most ``spacing`` apart in ``space.distance``."""
    read = state_reader(space)
    count = max(2, min(400, math.ceil(space.distance(a, b) / spacing) + 1))
    points = []
    for t in np.linspace(0.0, 1.0, count):
        space.interpolate(a, b, float(t), out)
        points.append(body(read(out)))
    return np.concatenate(points)


def _snapped(points, cell):
    """``points`` snapped to a grid of ``cell``, each occupied cell once (what the clearances are measured on)."""
    return np.unique(np.round(points / cell), axis=0) * cell


def _nearest(points, others):
    """For each row of ``points``, its distance to the nearest row of ``others`` (in chunks: no scipy)."""
    best = np.full(len(points), np.inf)
    for k in range(0, len(others), 2000):
        chunk = others[k:k + 2000]
        gaps = ((points[:, None, :] - chunk[None]) ** 2).sum(axis=2)
        best = np.minimum(best, gaps.min(axis=1))
    return np.sqrt(best)


def swept_world(kind, space, body, draw_state, perturb, rng, *, spacing, radii, clutter_box, margin):
    """A case on ``space``: a winding route of states and balls that block the start -> goal motion.

    ``draw_state(rng)`` gives a state's values; ``perturb(values, rng)`` a
    nearby state's. The route is start -> 1 or 2 random waypoints -> goal, each
    leg cut into pieces by ``space.interpolate`` and shifted by ``perturb``.
    One to three balls (radius in ``radii``, shrunk to keep ``margin`` from
    the route) are centred where the body passes along the motion start ->
    goal, farthest from the route's sweep first; up to three more lie in
    ``clutter_box`` (low, high) clear of the route. None when the draw fails
    (the caller draws again).
    """
    world = Balls(space, body)
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(world.is_valid)
    si.setStateValidityCheckingResolution(RESOLUTION)
    si.setup()
    write, read = state_writer(space), state_reader(space)
    a, b, out = si.allocState(), si.allocState(), si.allocState()

    def state(values, target):
        write(target, values)
        return target

    ends = [draw_state(rng) for _ in range(2)]
    route = [ends[0]] + [draw_state(rng) for _ in range(int(rng.integers(1, 3)))] + [ends[1]]
    rows = [route[0]]
    for p, q in zip(route[:-1], route[1:]):
        pieces = int(rng.integers(2, 5))
        for k in range(1, pieces):
            space.interpolate(state(p, a), state(q, b), k / pieces, out)
            rows.append(perturb(read(out), rng))
        rows.append(q)
    if not all(space.satisfiesBounds(state(r, a)) for r in rows):
        return None
    swept = np.concatenate([_sweep(space, body, state(p, a), state(q, b), spacing, out)
                            for p, q in zip(rows[:-1], rows[1:])])
    # on grids of cell margin / 2: each clearance is then at most margin / 2 * sqrt(d) too large
    cell = margin / 2
    swept = _snapped(swept, cell)
    straight = _snapped(_sweep(space, body, state(rows[0], a), state(rows[-1], b), spacing, out), cell)
    slack = cell * math.sqrt(swept.shape[1])
    clear = _nearest(straight, swept) - slack
    centres, radii_ = [], []
    for _ in range(int(rng.integers(1, 4))):
        i = int(np.argmax(clear))
        radius = min(rng.uniform(*radii), clear[i] - margin)
        if radius < radii[0]:
            break
        centres.append(straight[i])
        radii_.append(radius)
        clear = np.minimum(clear, np.maximum(0.0, np.linalg.norm(straight - straight[i], axis=1) - radius))
    if not centres:
        return None
    for _ in range(int(rng.integers(0, 4))):
        centre = rng.uniform(*clutter_box)
        radius = min(rng.uniform(*radii), float(_nearest(centre[None], swept)[0]) - slack - margin)
        if radius >= radii[0]:
            centres.append(centre)
            radii_.append(radius)
    world.centres, world.radii = np.array(centres), np.array(radii_)
    case = Case(kind, si, rows, owner=world)
    if not path_valid(si, path_of_rows(si, case.rows)):
        return None
    return case


def _retrying(build):
    """``build(rng)`` until it gives a case (each try draws new values from the same generator)."""
    def built(rng):
        while True:
            case = build(rng)
            if case is not None:
                return case
    return seeded(built)


def _bounded(space, low, high, dim):
    bounds = ob.RealVectorBounds(dim)
    bounds.setLow(float(low))
    bounds.setHigh(float(high))
    space.setBounds(bounds)
    return space


ROD_POINTS = 7


def _unit_quaternion(rng):
    q = rng.normal(size=4)
    return q / np.linalg.norm(q)


def _rod_axis(x, y, z, w):
    """The first column of the rotation matrix of the unit quaternion (x, y, z, w): where the rod points."""
    return (1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y + z * w), 2.0 * (x * z - y * w))


def se3_case(rng):
    length = rng.uniform(1.0, 2.5)
    along = np.linspace(-length / 2, length / 2, ROD_POINTS)[:, None]

    def body(values):
        return np.array(values[:3]) + along * np.array(_rod_axis(*values[3:]))

    def draw_state(rng):
        return (*rng.uniform(2.0, 8.0, 3), *_unit_quaternion(rng))

    def perturb(values, rng):
        return (*(np.asarray(values[:3]) + rng.normal(0.0, 0.3, 3)), *values[3:])

    space = _bounded(ob.SE3StateSpace(), 0.0, 10.0, 3)
    return swept_world("SE3", space, body, draw_state, perturb, rng, spacing=0.05, radii=(0.2, 0.8),
                       clutter_box=((0.0,) * 3, (10.0,) * 3), margin=0.1)


def chain_case(rng):
    links = int(rng.integers(3, 7))
    lengths = rng.uniform(0.8, 1.2, links) / links
    lengths = lengths.tolist()
    along = (1 / 3, 2 / 3, 1.0)

    def body(values):
        # a third, two thirds and the end of each link (plain floats: this runs in every validity check)
        points, x, y, heading = [], 0.0, 0.0, 0.0
        for angle, length in zip(values, lengths):
            heading += angle
            dx, dy = length * math.cos(heading), length * math.sin(heading)
            points += [(x + f * dx, y + f * dy) for f in along]
            x, y = x + dx, y + dy
        return np.array(points)

    def draw_state(rng):
        return tuple(wrap(v) for v in rng.uniform(-math.pi, math.pi, links))

    def perturb(values, rng):
        return tuple(wrap(v + rng.normal(0.0, 0.1)) for v in values)

    space = ob.CompoundStateSpace()
    for _ in range(links):
        space.addSubspace(ob.SO2StateSpace(), 1.0)
    space.lock()
    return swept_world("SO2-chain", space, body, draw_state, perturb, rng, spacing=0.05, radii=(0.04, 0.2),
                       clutter_box=((-1.2, -1.2), (1.2, 1.2)), margin=0.03)


def car_case(rng, kind, make_space):
    def body(values):
        return np.array([values[:2]])

    def draw_state(rng):
        return (*rng.uniform(4.0, 16.0, 2), wrap(rng.uniform(-math.pi, math.pi)))

    def perturb(values, rng):
        return (*(np.asarray(values[:2]) + rng.normal(0.0, 0.4, 2)), wrap(values[2] + rng.normal(0.0, 0.3)))

    space = _bounded(make_space(float(rng.uniform(0.5, 1.5))), 0.0, 20.0, 2)
    return swept_world(kind, space, body, draw_state, perturb, rng, spacing=0.05, radii=(0.3, 1.5),
                       clutter_box=((0.0, 0.0), (20.0, 20.0)), margin=0.1)


STRATEGIES = {
    "Rn": rn_cases(),
    "SE2": se2_cases(),
    "SE3": _retrying(se3_case),
    "SO2-chain": _retrying(chain_case),
    "Dubins": _retrying(lambda rng: car_case(rng, "Dubins", ob.DubinsStateSpace)),
    "ReedsShepp": _retrying(lambda rng: car_case(rng, "ReedsShepp", ob.ReedsSheppStateSpace)),
}

_SAMPLES = {}


def fixed_sample(kind):
    """:data:`SHARE_SAMPLE` fixed draws of a family (drawn once per session: the share tests share them)."""
    if kind not in _SAMPLES:
        _SAMPLES[kind] = sample(STRATEGIES[kind], SHARE_SAMPLE)
    return _SAMPLES[kind]


# -- the tests ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("kind", sorted(STRATEGIES))
@property_settings(EXAMPLES)
@given(data=st.data())
def test_every_post_processor_in_every_family(kind, data):
    check_every_post_processor(data.draw(STRATEGIES[kind], label="case"))


@pytest.mark.parametrize("kind", sorted(STRATEGIES))
def test_generated_cases_are_hard(kind):
    check_hard(kind, fixed_sample(kind))


def crosses_seam(rows):
    """Whether some motion between consecutive rows (joint angles) takes the short way across ±pi."""
    steps = np.abs(np.diff(np.asarray(rows), axis=0))
    return bool((steps > math.pi).any())


def test_chain_draws_cross_the_seam():
    cases = fixed_sample("SO2-chain")
    crossing = sum(crosses_seam(c.rows) for c in cases)
    assert crossing >= SEAM_SHARE * len(cases), f"only {crossing}/{len(cases)} chain paths cross the ±pi seam"


# -- paths of another space --------------------------------------------------------------------------------

def _plain_si(space):
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(lambda s: True)
    si.setup()
    return si


def _chain_space(links):
    space = ob.CompoundStateSpace()
    for _ in range(links):
        space.addSubspace(ob.SO2StateSpace(), 1.0)
    space.lock()
    return space


def _unbounded(space, dim):
    return _bounded(space, -100.0, 100.0, dim)


def foreign_paths(case):
    """``(label, si, rows)``: paths through the case's states (or what of them fits) on other spaces."""
    rows, width = case.rows, case.rows.shape[1]
    family = case.kind if not case.kind.startswith("R") or case.kind == "ReedsShepp" else "Rn"
    planar = np.column_stack([rows[:, :2], np.zeros(len(rows))])
    if family == "Rn":
        other = 3 if width != 3 else 7
        padded = np.hstack([rows, np.full((len(rows), max(0, other - width)), 0.5)])[:, :other]
        return [(f"an R^{other} path", _plain_si(_unbounded(ob.RealVectorStateSpace(other), other)), padded)]
    if family == "SE2":
        return [("an R^3 path", _plain_si(_unbounded(ob.RealVectorStateSpace(3), 3)), rows),
                ("a Dubins path", _plain_si(_unbounded(ob.DubinsStateSpace(1.0), 2)), rows)]
    if family == "SE3":
        return [("an R^7 path", _plain_si(_unbounded(ob.RealVectorStateSpace(7), 7)), rows),
                ("an SE(2) path", _plain_si(_unbounded(ob.SE2StateSpace(), 2)), planar)]
    if family == "SO2-chain":
        return [(f"a chain of {width - 1}", _plain_si(_chain_space(width - 1)), rows[:, :-1]),
                (f"a chain of {width + 1}", _plain_si(_chain_space(width + 1)),
                 np.column_stack([rows, np.linspace(-3.0, 3.0, len(rows))])),
                (f"an R^{width} path", _plain_si(_unbounded(ob.RealVectorStateSpace(width), width)), rows)]
    cars = {"Dubins": ob.DubinsStateSpace, "ReedsShepp": ob.ReedsSheppStateSpace}
    others = [("an SE(2) path", ob.SE2StateSpace())] + [
        (f"a {name} path", make(1.0)) for name, make in cars.items() if name != family]
    return [(label, _plain_si(_unbounded(space, 2)), rows) for label, space in others]


@pytest.mark.parametrize("kind", sorted(STRATEGIES))
def test_paths_of_another_space_are_refused(kind):
    case = fixed_sample(kind)[0]
    for label, other_si, rows in foreign_paths(case):
        for name in sorted(set(POST_PROCESSORS) - POLYGON_ONLY):
            path = path_of_rows(other_si, rows)
            length = path.length()
            try:
                processor = POST_PROCESSORS[name](case.si)
            except StateSpaceError:
                continue                # a refusal of the space itself: test_every_post_processor judges it
            with pytest.raises(PathError, match="same SpaceInformation"):
                processor.shorten(path)
            assert path.length() == length, f"{name} changed {label} before refusing it"


# -- a plain R^n space's arithmetic in Python (TautDropIn's vector route) ------------------------------------------

@pytest.mark.parametrize("dim", [2, 3, 7])
def test_vector_arithmetic_is_the_spaces_own_bit_for_bit(dim):
    from ompl import base as ob

    from ptr_ompl.adapters.spaces import vector_arithmetic
    from worlds import bounded_si

    si = bounded_si(ob.RealVectorStateSpace(dim), dim, 600.0, resolution=0.003)
    space = si.getStateSpace()
    rng = np.random.default_rng(dim)
    states = []
    for row in rng.uniform(-50.0, 650.0, size=(40, dim)):
        s = si.allocState()
        for k, v in enumerate(row):
            s[k] = float(v)
        states.append(s)
    ops = vector_arithmetic(si, states)
    assert ops is not None and ops.dimension == dim
    out = si.allocState()
    for a, b in zip(states[:-1], states[1:]):
        va, vb = ops.read(a), ops.read(b)
        assert si.distance(a, b) == ops.distance(va, vb)
        assert space.validSegmentCount(a, b) == ops.segment_count(va, vb)
        for t in rng.uniform(0.0, 1.0, size=5):
            space.interpolate(a, b, float(t), out)
            assert ops.read(out) == ops.interpolate(va, vb, float(t))
    ops.write(out, ops.read(states[3]))
    assert ops.read(out) == ops.read(states[3])


def test_vector_arithmetic_only_for_a_plain_set_up_real_vector_space():
    from ompl import base as ob

    from ptr_ompl.adapters.spaces import vector_arithmetic
    from worlds import bounded_si

    class MySpace(ob.RealVectorStateSpace):      # a user's space may override distance or interpolate
        pass

    def one_state(si):
        return [si.allocState()]

    assert vector_arithmetic(bounded_si(ob.SE2StateSpace(), 2, 10.0), []) is None
    user = bounded_si(MySpace(2), 2, 10.0)
    assert vector_arithmetic(user, one_state(user)) is None
    fresh = bounded_si(ob.RealVectorStateSpace(2), 2, 10.0, setup=False)      # validSegmentCount is 0 there
    assert vector_arithmetic(fresh, one_state(fresh)) is None


def test_validity_test_is_the_checker_in_force():
    from ompl import base as ob

    from ptr_ompl.adapters import CountingValidityChecker
    from ptr_ompl.adapters.core import validity_test
    from worlds import bounded_si

    si = bounded_si(ob.RealVectorStateSpace(2), 2, 10.0)
    checker = CountingValidityChecker(si, lambda s: s[0] < 5.0)
    si.setStateValidityChecker(checker)
    test = validity_test(si)
    s = si.allocState()
    s[0], s[1] = 4.0, 1.0
    assert test(s) is True and checker.calls == 1
    s[0] = 6.0
    assert test(s) is False and si.isValid(s) is False and checker.calls == 3
    plain = bounded_si(ob.RealVectorStateSpace(2), 2, 10.0, lambda s: s[1] < 5.0)   # a callable: OMPL wraps it
    s[1] = 7.0
    assert validity_test(plain)(s) is False
    s[1] = 3.0
    assert validity_test(plain)(s) is True
