"""The tests' one fixture module: hypothesis strategies of random worlds and valid paths in them, the OMPL set-ups
the tests share (:func:`bounded_si`, :func:`discrete_space_information`, :func:`rrt_path`) and the properties every
post-processor promises on any si (:func:`check_every_post_processor`)."""

import math

import numpy as np
from hypothesis import assume
from hypothesis import strategies as st

from ptr_ompl import PolygonMap

SIZE = 100.0

# The property tests on generated worlds assert that at least this share of their results keeps more than
# two points (issue 12): a generator that drifts back to straight, unobstructed answers fails them.
NONTRIVIAL_SHARE = 0.8
SHARE_SAMPLE = 40          # draws of the generator that the share tests look at


@st.composite
def obstacles(draw, *, size=SIZE, max_count=8):
    """Rectangles and triangles inside a size x size map; they may overlap."""
    count = draw(st.integers(0, max_count))
    result = []
    coord = st.floats(0.0, size, allow_nan=False, allow_infinity=False).map(lambda v: round(v, 1))
    for _ in range(count):
        if draw(st.booleans()):
            x0, x1 = sorted((draw(coord), draw(coord)))
            y0, y1 = sorted((draw(coord), draw(coord)))
            if x1 - x0 < 1 or y1 - y0 < 1:
                continue
            result.append([(x0, y0), (x1, y0), (x1, y1), (x0, y1)])
        else:
            pts = [(draw(coord), draw(coord)) for _ in range(3)]
            (ax, ay), (bx, by), (cx, cy) = pts
            if abs((bx - ax) * (cy - ay) - (by - ay) * (cx - ax)) < 2.0:
                continue
            result.append(pts)
    return result


def probe_world(obs, size=SIZE):
    """A PolygonMap over ``obs`` for geometry-only tests: start and goal are two free grid points."""
    import shapely

    region = shapely.union_all([shapely.Polygon(o) for o in obs]) if obs else shapely.Polygon()
    grid = [(x, y) for x in np.linspace(0, size, 21) for y in np.linspace(0, size, 21)]
    free = [p for p in grid if not region.intersects(shapely.Point(p))]
    assume(len(free) >= 2)
    return PolygonMap(size, size, obs, free[0], free[-1])


def random_walk(world, start, rng, *, steps=40, step=12.0):
    """A valid polyline from ``start``: random steps, each kept only if its segment is free."""
    points = [tuple(start)]
    for _ in range(steps * 4):
        if len(points) > steps:
            break
        angle = rng.uniform(0, 2 * math.pi)
        length = rng.uniform(0.5, step)
        x, y = points[-1]
        candidate = (x + length * math.cos(angle), y + length * math.sin(angle))
        if world.segment_free(points[-1], candidate):
            points.append(candidate)
    return points


def _inside(points, size, margin):
    return all(margin <= c <= size - margin for p in points for c in p)


def _wall_across(a, b, rng, size):
    """A wall (rectangle) straddling segment a-b and a detour around one of its ends: ``(wall, p1, p2)``, or
    None when the wall or the detour would leave the map."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    u = (b - a) / math.dist(a, b)
    n = np.array([-u[1], u[0]])
    centre = a + rng.uniform(0.35, 0.65) * math.dist(a, b) * u
    half = rng.uniform(1.0, 4.0)                            # half the wall's thickness
    reach = rng.uniform(4.0, 30.0, 2)                       # how far it reaches to either side
    wall = [centre + i * half * u + j * n for i, j in ((-1, -reach[0]), (1, -reach[0]), (1, reach[1]),
                                                      (-1, reach[1]))]
    margin = rng.uniform(2.0, 8.0)
    side = int(rng.integers(2))
    for s in (side, 1 - side):
        lateral = (1 if s else -1) * (reach[s] + margin) * n
        p1, p2 = centre - (half + margin) * u + lateral, centre + (half + margin) * u + lateral
        if _inside(wall, size, 0.5) and _inside([p1, p2], size, 1.0):
            return [tuple(map(float, v)) for v in wall], tuple(map(float, p1)), tuple(map(float, p2))
    return None


def blocked_world(rng, *, size=SIZE, max_clutter=6):
    """A PolygonMap whose start does not see its goal, and a valid winding path between them.

    Built so that something is in the way: a wall (a rectangle) straddles the
    straight start-goal segment and the path goes around one of its ends
    (start -> before the wall -> past it -> goal); in about half the worlds a
    second wall blocks the longest of those legs, with a detour of its own.
    Each leg is then cut into pieces shifted sideways at random while they
    stay free, and up to ``max_clutter`` random rectangles and triangles lie
    off the path. Any valid result of a post-processor therefore keeps more
    than two points. Returns ``(world, points)``; deterministic in ``rng``.
    """
    import shapely

    while True:
        start = rng.uniform(5, size - 5, 2)
        angle = rng.uniform(0, 2 * math.pi)
        goal = start + rng.uniform(45, 95) * np.array([math.cos(angle), math.sin(angle)])
        if not _inside([goal], size, 5):
            continue
        first = _wall_across(start, goal, rng, size)
        if first is None:
            continue
        wall, p1, p2 = first
        obs = [wall]
        route = [tuple(map(float, start)), p1, p2, tuple(map(float, goal))]
        if rng.random() < 0.5:
            k = max(range(3), key=lambda i: math.dist(route[i], route[i + 1]))
            second = _wall_across(route[k], route[k + 1], rng, size)
            if second is not None:
                wall2, q1, q2 = second
                longer = route[:k + 1] + [q1, q2] + route[k + 1:]
                others = [shapely.LineString(route[i:i + 2]) for i in range(3) if i != k]
                if (not shapely.Polygon(wall2).intersects(shapely.union_all(others + [shapely.Polygon(wall)]))
                        and not shapely.LineString(longer).intersects(shapely.Polygon(wall))):
                    obs.append(wall2)
                    route = longer
        corridor = shapely.LineString(route).buffer(1.0)
        for _ in range(int(rng.integers(0, max_clutter + 1))):
            if rng.random() < 0.5:
                x0, y0 = rng.uniform(0, size - 3, 2)
                w, h = rng.uniform(2, 25, 2)
                shape = [(x0, y0), (min(x0 + w, size), y0), (min(x0 + w, size), min(y0 + h, size)),
                         (x0, min(y0 + h, size))]
            else:
                shape = [tuple(rng.uniform(0, size, 2)) for _ in range(3)]
            polygon = shapely.Polygon(shape)
            if polygon.area > 2.0 and polygon.is_valid and not polygon.intersects(corridor):
                obs.append([tuple(map(float, v)) for v in shape])
        world = PolygonMap(size, size, obs, route[0], route[-1], name="generated")
        points = [route[0]]
        for a, b in zip(route[:-1], route[1:]):
            a, b = np.array(a), np.array(b)
            pieces = int(rng.integers(2, 7))
            across = np.array([-(b - a)[1], (b - a)[0]]) / math.dist(a, b)
            for k in range(1, pieces):
                candidate = a + (b - a) * k / pieces + rng.normal(0, 4.0) * across
                target = tuple(map(float, b))
                if (_inside([candidate], size, 0.5) and world.segment_free(points[-1], candidate)
                        and world.segment_free(candidate, target)):
                    points.append(tuple(map(float, candidate)))
            points.append(tuple(map(float, b)))
        if world.path_free(points) and not world.segment_free(points[0], points[-1]):
            return world, points


@st.composite
def worlds_with_paths(draw, *, size=SIZE):
    """A PolygonMap and a valid path of >= 4 points in it whose start does not see its end.

    See :func:`blocked_world`; :func:`random_walk_worlds` draws the old, mostly unobstructed, random walks.
    """
    return blocked_world(np.random.default_rng(draw(st.integers(0, 2**32 - 1))), size=size)


@st.composite
def random_walk_worlds(draw, *, size=SIZE):
    """A PolygonMap and a valid random walk of >= 3 points in it (the map's start and goal are its ends).

    Random obstacles and a random walk: the walk's end nearly always sees its start.
    """
    obs = draw(obstacles(size=size))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    probe = probe_world(obs, size)  # only its free-space tests are used
    start = tuple(rng.uniform(0, size, 2))
    assume(probe.is_free(start))
    points = random_walk(probe, start, rng, steps=draw(st.integers(2, 40)))
    assume(len(points) >= 3 and points[0] != points[-1])
    return PolygonMap(size, size, obs, points[0], points[-1], name="generated"), points


def sample(strategy, count):
    """``count`` draws of ``strategy`` in a fixed sequence (hypothesis derandomized), for share tests."""
    from hypothesis import HealthCheck, given, settings

    drawn = []

    @settings(max_examples=count, derandomize=True, database=None, deadline=None,
              suppress_health_check=list(HealthCheck))
    @given(strategy)
    def collect(case):
        drawn.append(case)

    collect()
    return drawn


def polyline_length(points):
    xy = np.asarray(points, dtype=float)
    return float(np.hypot(*np.diff(xy, axis=0).T).sum()) if len(xy) > 1 else 0.0


# -- R^n worlds: a slab with a square hole across the straight start-goal segment ---------------------------

class BoxWorld:
    """Obstacles in the unit cube ``[0, 1]^dim``: axis-aligned boxes and balls; their interiors are not free."""

    def __init__(self, dim, boxes, balls):
        self.dim = dim
        self.lows = np.array([lo for lo, _ in boxes], dtype=float).reshape(-1, dim)
        self.highs = np.array([hi for _, hi in boxes], dtype=float).reshape(-1, dim)
        self.centres = np.array([c for c, _ in balls], dtype=float).reshape(-1, dim)
        self.radii = np.array([r for _, r in balls], dtype=float)

    def is_free(self, point):
        p = np.asarray(point, dtype=float)
        if (p < 0.0).any() or (p > 1.0).any():
            return False
        if ((p > self.lows) & (p < self.highs)).all(axis=1).any():
            return False
        return not (((self.centres - p) ** 2).sum(axis=1) < self.radii ** 2).any()

    def segment_free(self, a, b, margin=1e-6):
        """True when segment a-b stays in the cube and ``margin`` away from every obstacle (conservative)."""
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        if not (self.is_free(a) and self.is_free(b)):
            return False
        d = b - a
        for lo, hi in zip(self.lows - margin, self.highs + margin):      # Liang-Barsky clipping
            t0, t1 = 0.0, 1.0
            for k in range(self.dim):
                if abs(d[k]) < 1e-15:
                    if not lo[k] <= a[k] <= hi[k]:
                        t0, t1 = 1.0, 0.0
                        break
                else:
                    ta, tb = sorted(((lo[k] - a[k]) / d[k], (hi[k] - a[k]) / d[k]))
                    t0, t1 = max(t0, ta), min(t1, tb)
                if t0 > t1:
                    break
            if t0 <= t1:
                return False
        for c, r in zip(self.centres, self.radii):
            t = min(1.0, max(0.0, float(np.dot(c - a, d) / max(np.dot(d, d), 1e-300))))
            if math.dist(a + t * d, c) < r + margin:
                return False
        return True

    def path_free(self, points):
        return all(self.segment_free(a, b) for a, b in zip(points[:-1], points[1:]))


def slab_world(rng, dim, *, max_balls=4):
    """A :class:`BoxWorld` in ``[0, 1]^dim`` whose start does not see its goal, and a valid winding path.

    A slab ``x_0 in [c - h, c + h]`` (made of ``2 (dim - 1)`` boxes) crosses the
    cube between the start (``x_0 <= 0.25``) and the goal (``x_0 >= 0.75``);
    its square hole lies off the straight segment, and the path goes through
    the hole, each leg cut into pieces shifted at random while they stay free.
    Up to ``max_balls`` balls lie off the route. Returns ``(world, points)``
    (tuples of floats); deterministic in ``rng``.
    """
    while True:
        start, goal = rng.uniform(0.1, 0.9, dim), rng.uniform(0.1, 0.9, dim)
        start[0], goal[0] = rng.uniform(0.05, 0.25), rng.uniform(0.75, 0.95)
        c, h, w = rng.uniform(0.4, 0.6), rng.uniform(0.02, 0.05), rng.uniform(0.05, 0.12)
        cross = start + (c - start[0]) / (goal[0] - start[0]) * (goal - start)
        hole = rng.uniform(0.1 + w, 0.9 - w, dim)
        if np.abs(hole[1:] - cross[1:]).max() < w + 0.03:
            continue                                    # the straight segment would pass through the hole
        boxes = []
        for k in range(1, dim):
            lo, hi = np.full(dim, -1.0), np.full(dim, 2.0)   # beyond the cube: no free seam on its faces
            lo[0], hi[0] = c - h, c + h
            below, above = hi.copy(), lo.copy()
            below[k], above[k] = hole[k] - w, hole[k] + w
            boxes += [(lo, below), (above, hi)]
        margin = rng.uniform(0.03, 0.1)
        p1, p2 = hole.copy(), hole.copy()
        p1[0], p2[0] = c - h - margin, c + h + margin
        route = [start, p1, p2, goal]
        balls = []
        for _ in range(int(rng.integers(0, max_balls + 1))):
            centre, radius = rng.uniform(0, 1, dim), rng.uniform(0.03, 0.12)
            clear = BoxWorld(dim, [], [(centre, radius + 0.02)])
            if all(clear.segment_free(a, b) for a, b in zip(route[:-1], route[1:])):
                balls.append((centre, radius))
        world = BoxWorld(dim, boxes, balls)
        points = [start]
        for a, b in zip(route[:-1], route[1:]):
            pieces = int(rng.integers(2, 7))
            for k in range(1, pieces):
                candidate = a + (b - a) * k / pieces + rng.normal(0, 0.04, dim)
                if world.segment_free(points[-1], candidate) and world.segment_free(candidate, b):
                    points.append(candidate)
            points.append(b)
        points = [tuple(map(float, p)) for p in points]
        if world.path_free(points) and not world.segment_free(points[0], points[-1]):
            return world, points


# -- OMPL paths of any space as rows of floats ------------------------------------------------------------------

def path_rows(si, path):
    """A path on ``si``: its states as an ``(n, d)`` float array, each row what
    :func:`ptr_ompl.adapters.spaces.state_reader` reads (coordinates; (x, y, yaw) for SE(2); ...)."""
    from ptr_ompl.adapters.spaces import state_reader

    read = state_reader(si.getStateSpace())
    states = path.getStates()
    rows = [read(s) for s in states]
    del states
    return np.array(rows, dtype=float).reshape(len(rows), -1)


def path_of_rows(si, rows):
    """A new ``og.PathGeometric`` on ``si`` through ``rows`` (see :func:`path_rows`)."""
    from ompl import geometric as og

    from ptr_ompl.adapters.spaces import state_writer

    write = state_writer(si.getStateSpace())
    path = og.PathGeometric(si)
    state = si.allocState()
    for row in np.asarray(rows, dtype=float).tolist():
        write(state, row)
        path.append(state)            # append clones the state
    return path


def path_valid(si, path):
    """Every state passes ``si.isValid`` and every segment ``si.checkMotion``: valid under si's own checkers."""
    states = path.getStates()
    ok = all(si.isValid(s) for s in states) and all(si.checkMotion(a, b) for a, b in zip(states[:-1], states[1:]))
    del states
    return ok


def bounded_si(space, dim, high, checker=lambda state: True, *, resolution=None, setup=True):
    """A SpaceInformation over ``space`` with its first ``dim`` coordinates in [0, high] and ``checker``
    behind OMPL's default discrete motion validator (at ``resolution``, when given)."""
    from ompl import base as ob

    bounds = ob.RealVectorBounds(dim)
    bounds.setLow(0.0)
    bounds.setHigh(float(high))
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(checker)
    if resolution is not None:
        si.setStateValidityCheckingResolution(resolution)
    if setup:
        si.setup()
    return si


def discrete_space_information(world, resolution):
    """R^2 over ``world``, ``world.is_free`` behind OMPL's default discrete motion validator at ``resolution``, set
    up: the bench's ``--checker discrete`` (:func:`ptr_ompl.benchmark.setups.make_setup`), as a user's script has it."""
    from ptr_ompl.benchmark.setups import make_setup

    si = make_setup(world, "discrete", resolution).si
    si.setup()
    return si


def rrt_path(world, seed, time_limit=5.0):
    """``world``'s SimpleSetup after RRT (range ``world.step``, OMPL seeded with ``seed``) found an exact path."""
    from ompl import geometric as og

    from ptr_ompl import seed_ompl

    seed_ompl(seed)
    ss = world.simple_setup()
    planner = og.RRT(ss.getSpaceInformation())
    planner.setRange(world.step)
    ss.setPlanner(planner)
    ss.solve(time_limit)
    assert ss.haveExactSolutionPath()
    return ss


# -- The properties every post-processor promises on any si (test_si_properties, test_spaces_properties) -----

POLYGON_ONLY = {"HomotopicShortestPath"}    # computed on the polygon map itself: refuses any other si
LENGTH_TOLERANCE = 1e-9     # relative: the lengths are sums of the same si.distance calls

# What a refusal may name, and whether the space truly lacks it (its own answers). "symmetric" alone
# stands for either symmetry; "metric" must be a word of its own ("symmetric" contains it).
_PROPERTIES = (
    (r"hasSymmetricDistance|symmetric distance", lambda sp: not sp.hasSymmetricDistance()),
    (r"hasSymmetricInterpolate|symmetric interpolat", lambda sp: not sp.hasSymmetricInterpolate()),
    (r"isMetricSpace|\bmetric\b|triangle inequality", lambda sp: not sp.isMetricSpace()),
    (r"\bsymmetric\b|\basymmetric\b",
     lambda sp: not (sp.hasSymmetricDistance() and sp.hasSymmetricInterpolate())),
)


class Case:
    """An ``si``, what keeps it alive, and a valid input path on it as rows (:func:`path_rows`)."""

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


def check_refusal(case, name, error):
    """A StateSpaceError from ``name`` is a promise kept only if it names a property ``case``'s space lacks."""
    import re

    space = case.si.getStateSpace()
    message = str(error)
    named = [pattern for pattern, lacks in _PROPERTIES if re.search(pattern, message)]
    assert named, f"{name} refused {case.kind} without naming a property of the space: {message!r}"
    assert any(lacks(space) for pattern, lacks in _PROPERTIES if pattern in named), (
        f"{name} refused {case.kind} for a property the space has: {message!r}")


def check_post_processor(case, name):
    """Run ``name`` on a copy of the case's path, then on its own result, asserting the properties each time.

    The second call is where "nothing changed" answers come from (PTR's result
    is a fixpoint), so ``shorten()``'s return value is tested both ways. A
    post-processor may refuse the space (StateSpaceError, when built or in
    ``rewire`` before touching the path) if it names a property the space
    lacks (:func:`check_refusal`). Returns the first result's rows (None for
    a refusal or a polygon-only post-processor).
    """
    import pytest

    from ptr_ompl import POST_PROCESSORS, StateSpaceError

    cls = POST_PROCESSORS[name]
    if name in POLYGON_ONLY:
        with pytest.raises(StateSpaceError, match="PolygonMap"):      # the message names what it needs
            cls(case.si)
        return None
    try:
        processor = cls(case.si)
    except StateSpaceError as error:
        check_refusal(case, name, error)
        return None
    assert processor.world is None, f"{name}: took the polygon fast path on {case.kind}"
    after = check_rewire(case, name, processor, case.rows)
    if after is not None:
        check_rewire(case, name, processor, after)
    return after


def check_rewire(case, name, processor, before):
    """One ``processor.rewire`` on a path through ``before`` (rows): the properties; the result's rows
    (None when it refused the space, leaving the path as it was)."""
    from ptr_ompl import StateSpaceError

    si = case.si
    path = path_of_rows(si, before)
    length = path.length()
    checks = case.validator.checks if case.validator is not None else None
    try:
        changed = processor.shorten(path)
    except StateSpaceError as error:
        check_refusal(case, name, error)
        untouched = path_rows(si, path)
        assert untouched.shape == before.shape and np.array_equal(untouched, before), (
            f"{name} refused {case.kind} after changing the path")
        return None
    if checks is not None:
        assert case.validator.checks > checks, f"{name} never asked si.checkMotion on {case.kind}"
    after = path_rows(si, path)
    states = path.getStates()
    bad_state = next((i for i, s in enumerate(states) if not si.isValid(s)), None)
    bad_motion = next((i for i in range(len(states) - 1) if not si.checkMotion(states[i], states[i + 1])), None)
    del states
    assert bad_state is None, f"{name} left state {bad_state} {after[bad_state].tolist()} invalid on {case.kind}"
    assert bad_motion is None, (f"{name} left motion {bad_motion} -> {bad_motion + 1} "
                                f"{after[bad_motion].tolist()} -> {after[bad_motion + 1].tolist()} "
                                f"invalid under {case.kind}'s si.checkMotion")
    assert path.length() <= length * (1 + LENGTH_TOLERANCE), (
        f"{name} lengthened {length!r} to {path.length()!r} on {case.kind}")
    # bit for bit: == on the floats (yaw included for SE(2)), not approx
    assert after[0].tolist() == before[0].tolist(), f"{name} moved the start on {case.kind}"
    assert after[-1].tolist() == before[-1].tolist(), f"{name} moved the goal on {case.kind}"
    same = after.shape == before.shape and np.array_equal(after, before)
    assert changed is (not same), (f"{name}.shorten() returned {changed} but the path "
                                   f"{'did not change' if same else 'changed'} on {case.kind}")
    return after


def seeded(build):
    """A strategy of ``build(rng)`` over numpy generators seeded by hypothesis."""
    return st.integers(0, 2**32 - 1).map(lambda seed: build(np.random.default_rng(seed)))


def check_every_post_processor(case):
    """:func:`check_post_processor` for every registered post-processor on ``case`` (a valid input path);
    where si forbids the straight start-goal motion, no result may be that motion. Every post-processor
    runs before the test fails, and the failure lists each one's broken promise."""
    from ptr_ompl import POST_PROCESSORS
    from ptr_ompl.adapters import polygon_validator_of

    si = case.si
    assert polygon_validator_of(si) is None                 # the polygon fast path is off for every processor
    assert path_valid(si, path_of_rows(si, case.rows)), "the generated input must be valid under its own si"
    blocked = not case.straight_free()
    broken = []
    for name in sorted(POST_PROCESSORS):
        try:
            after = check_post_processor(case, name)
            if after is not None and blocked:
                assert len(after) > 2, f"{name} went straight where {case.kind}'s checker forbids it"
        except Exception as error:  # noqa: BLE001 (an assertion here, or anything a post-processor raised)
            message = str(error).split("\n")[0]
            mine = isinstance(error, AssertionError) and message.startswith(name)
            broken.append(message if mine else f"{name} raised {type(error).__name__}: {message}")
    assert not broken, f"{len(broken)} post-processor(s) broke a promise on {case!r}:\n" + "\n".join(broken)


def blocked_count(cases):
    """How many of ``cases`` have a path of > 2 states and a start-goal motion that their si forbids."""
    return sum(len(c.rows) > 2 and not c.straight_free() for c in cases)


def property_settings(examples):
    """Hypothesis settings of the property tests on generated cases: ``examples`` draws, no shrinking (a
    smaller seed is only another world, and each example costs a second or so), no deadline."""
    from hypothesis import HealthCheck, Phase, settings

    return settings(max_examples=examples, deadline=None, phases=[Phase.explicit, Phase.reuse, Phase.generate],
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])


def check_hard(kind, cases):
    """The properties say little where the answer is the straight start-goal motion: in at least
    :data:`NONTRIVIAL_SHARE` of ``cases``, si itself must forbid that motion."""
    blocked = blocked_count(cases)
    assert blocked >= NONTRIVIAL_SHARE * len(cases), f"{kind}: the straight motion is forbidden in {blocked}/{len(cases)}"
