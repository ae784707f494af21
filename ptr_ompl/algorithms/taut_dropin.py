"""A drop-in post-processor's algorithm: cheap in validity-checker calls, safe at the checker's resolution.

Nothing here knows about OMPL. The caller supplies, for opaque states:

* ``is_valid(x)``: the user's state validity checker (the only thing that costs);
* ``interpolate(a, b, t)``: a new state on the space's geodesic from ``a`` to ``b``;
* ``distance(a, b)``: the space's metric;
* ``segment_count(a, b)``: how many pieces a discrete motion validator cuts
  ``a -> b`` into (OMPL's ``space.validSegmentCount``);
* ``key(x)``: a hashable key of a state's coordinates (or None: no cache).

A motion ``a -> b`` is tested as OMPL's ``DiscreteMotionValidator`` tests it
(``b`` first, then the ``nd - 1`` interior states ``interpolate(a, b, j / nd)``
in bisection order, stopping at the first invalid one), on the very same
states, so a motion this module accepts is one ``si.checkMotion`` accepts.
Answers are cached by ``key``. A blocked motion usually costs a few calls;
a free one costs ``nd``: the algorithm is shaped around that.

The algorithm (:func:`taut_dropin`):

0. **Grid states.** Every path segment lies on a tested motion ``x -> y``
   cut into ``n = segment_count(x, y)`` pieces, and its end states are grid
   states ``interpolate(x, y, i / n)`` of it. A piece between grid states
   ``i0 < i1`` has ``validSegmentCount == i1 - i0`` (pieces are no longer
   than the validator's step), so OMPL tests it on the motion's own states:
   checking it again is a cache hit, and cutting a path at grid states never
   creates an untested motion.
1. **Greedy galloping shortcuts** over the input's states and the grid
   states of its motions (every ``dense`` pieces). Every input state is
   tested first (one call each); input motions are tested only as far as the
   output keeps them (lazy validation). From an anchor ``a`` the probes
   ``a + 2, a + 4, a + 8, ...`` and the last state are tested farthest
   first until one is free (a blocked probe costs a few calls, a free one its
   length, so the search pays for one free motion, not for every doubling;
   a free far probe jumps to the other side of an obstacle), then
   ``jump_bisections`` rounds of bisection towards the blocked probe above.
2. **Corner cutting.** At every interior vertex ``v`` (legs to ``a`` and
   ``b``) the corner is cut by the motion between the grid states ``k``
   pieces from ``v`` on both legs; the largest ``k`` first (it merges ``v``
   away; accepted only if the same cut continued further out, into the
   neighbouring segments, is free too), else ``k`` is bisected
   (``bisections`` rounds). Only that short motion is tested, never the
   legs. A corner whose merge would gain less than ``min_gain`` times the
   path's length is left alone (its tests would cost more than it can
   give). ``max_sweeps`` sweeps at most, fewer when one gains less than
   ``tolerance``.
3. **Long shortcuts.** The motions between two vertices of the path that
   would save the most (at least 5% of the length) are tested, largest
   saving first, ``long_tests`` at most (a blocked one costs a few calls):
   a free one leaves the homotopy class that the input and the greedy jumps
   stayed in (an RRT path around the far side of an obstacle); then step 2
   again.
4. **Standoff (the safety rule).** The checker's samples can miss the corner
   of an obstacle that a tight motion clips between two of them; the 10x
   finer re-check finds it. So every motion limited by a blocked one (a jump
   short of a blocked probe, a cut short of a blocked cut, a merge whose
   outer probe is blocked) backs off, at least ``margin`` grid pieces, until
   its line lies ``standoff`` validator steps farther from the blocked state
   than the tight line did (distances from the metric alone), and is tested
   there. ``safety`` > 1 adds a walk on ``safety`` times as many states to
   every accepted motion (off by default: on the generated mazes it cost
   more calls than simplifyMax's total and still collided at 10x in every
   result; the standoff did not).
   Where the space is no metric space (``metric=False``: Dubins) the
   standoff is off, and so are step 2, step 1's bisection and the cache (the
   ``NONMETRIC_*`` constants): a cut there is a new curve costing its length.
5. **Final gate.** The pieces the path keeps are tested (cache hits, up to
   rounding); if one fails, the path of step 1 is returned.

Budgets: ``max_checks`` (validity-checker calls) and ``max_time`` (seconds)
stop the search (in step 1: the input is returned unchanged; later: the
path so far); the final gate still runs, so the result is always valid.
Colliding input: an invalid input state raises ``ValueError``; a blocked
input motion that no jump passes over raises ``ValueError``; one that a
tested jump passes over is dropped and the result is valid. A valid input is
never refused: where a piece between two grid states of an input motion fails
on states of its own (its walk need not hit the motion's states), step 1 runs
again over the input's vertices only.
"""

from __future__ import annotations

from .dropin_corners import SAFETY_RETRIES, long_shortcuts, sweep_corners
from .dropin_walker import (Budget, BudgetExhausted, DiscreteWalker, DropInStats, Segment, line_distance, standoff_backoff,
                            tally)

__all__ = ["taut_dropin", "MARGIN", "TOLERANCE", "MAX_SWEEPS", "BISECTIONS", "SAFETY", "JUMP_BISECTIONS", "DENSE",
           "ROUNDS", "STANDOFF", "MIN_GAIN", "LONG_TESTS", "NONMETRIC_JUMP_BISECTIONS", "NONMETRIC_MAX_SWEEPS",
           "NONMETRIC_DENSE", "NONMETRIC_CACHE"]

# The rules' constants (issue 16, point 7: no user tunes them; the pure function takes them as keywords for
# the tests only). Each comment says why it has its value.
MARGIN = 1            # grid pieces a motion limited by a blocked one backs off at least: one piece is one
                      # validator step, the least that moves its states off the ones that just passed
TOLERANCE = 1e-3      # a corner sweep gaining less than this share of the length ends the cutting: a further
                      # sweep costs a motion test per corner for less than the length's 0.1%
MAX_SWEEPS = 5        # corner sweeps at most: each sweep tests every corner again, and after the first few
                      # the gains are below TOLERANCE anyway; five bounds the cost of a zig-zag input
BISECTIONS = 5        # rounds of bisection of a corner's cut: 2^-5 of the leg, finer than the standoff moves
SAFETY = 1            # accepted motions walked on this many times the validator's states (1: none). Off: on
                      # the generated mazes a finer walk cost more calls than simplifyMax's total and still
                      # collided at 10x; the standoff did not. The OMPL class's `recheck` sets it
JUMP_BISECTIONS = 3   # rounds of step 1's bisection between the last free and the first blocked jump: each free
                      # probe costs its length, and the corner cuts recover what a coarser jump leaves
KNOWN_SLACK = 4       # a backed-off jump takes a tested one up to 1/this of the jump further back (no new test)
DENSE = 1             # step 1 also jumps between the grid states of the input's motions, every this many: 1,
                      # every state, lets a jump start mid-segment, where an obstacle's shadow ends
ROUNDS = 1            # greedy shortcut + corner-cutting rounds: a second round's jumps over the cut path cost a
                      # full walk of it and were not measured to pay
LONG_TESTS = 128      # motions between vertices tested for a shortcut out of the homotopy class, largest saving
                      # first: a blocked one costs a few calls, so 128 stay cheap beside a path's own walk
MIN_GAIN = 5e-4       # share of the length: a corner whose merge would gain less is left alone (its tests would
                      # cost more calls than the 0.05% it can give)
STANDOFF = 0.5        # validator steps a backed-off motion keeps farther from the blocked state than the tight one:
                      # the checker's samples can miss a corner a tight motion clips between two of them. Used
                      # only where the space is a metric space (Heron's formula needs one); elsewhere 0: MARGIN
# Where the space is no metric space (Dubins: no symmetry, no triangle inequality), a cheaper schedule. There a
# free motion costs its length and a Dubins curve between two states on the legs of a corner is a new curve,
# not a chord: the corner cuts cost 920-1080 validity calls a path (median, 10 RRT / RRTConnect paths) for a
# 17-27% shorter result, twice simplifyMax's whole run (562 / 640); the jumps' bisection rounds another
# 320-370. Without both (and with the long shortcuts) the result is still 4% shorter than simplifyMax's at
# 0.75-0.8x its calls (python -m ptr_ompl.tools.dropin_spaces --space dubins --trials 30 --seed 0). On the
# bench's paper maps with a 20 px radius it is 1.9-2.6% longer than simplifyMax's at 0.68-0.78x its calls, and one
# sweep of cuts made it shorter but at more calls than simplifyMax's (docs/results-spaces.md).
NONMETRIC_JUMP_BISECTIONS = 0   # the farthest free probe is taken as it is: each bisection round costs a free motion
NONMETRIC_MAX_SWEEPS = 0        # no corner cuts (above)
NONMETRIC_DENSE = 2             # jumps from every second grid state: half the candidate states to build and as short
                                # (measured: 51.7 / 57.1 against 51.8 / 57.5 with every state, RRT / RRTConnect)
NONMETRIC_CACHE = False         # no cache of answers: its hits come from walking pieces of tested motions again (the
                                # cuts, the gate), and without cuts they were 8% of the calls, while a key a state
                                # walked cost more CPU time than they saved: 0.87-0.88x the time without, at 1.08x
                                # the calls (8 RRT and 8 RRTConnect paths, interleaved in one process, least of 5 runs)


class _BlockedInput(ValueError):
    """Step 1 found a piece of the input it could neither pass over nor walk."""


def _length(points, distance):
    return sum(distance(points[i], points[i + 1]) for i in range(len(points) - 1))


def _greedy_shortcut(points, walker, distance, checked, safety, adjacent_known=False, margin=0,
                     jump_bisections=None, standoff=0.0):
    """Step 1: galloping greedy jumps over the input states; ``checked`` collects tested (i, j) pairs.

    Returns the kept indices. Raises ValueError on a blocked input segment the
    result would need (the input collides there and nothing jumps over it).
    """
    n = len(points)
    kept = [0]
    a = 0
    while a < n - 1:
        blocked = {}                     # index -> fraction of the blocked state along a -> index
        free = set()

        def free_to(j, a=a, blocked=blocked, free=free):
            ok, t = walker.motion(points[a], points[j])
            if ok:
                free.add(j)
            else:
                blocked[j] = t
            return ok

        # Probes a + 2, a + 4, a + 8, ... and the last state, farthest first: a blocked one costs a few
        # calls, a free one its length, so the farthest free one is found paying for one free motion (and
        # a free far probe jumps to the other side of an obstacle: a shorter homotopy class, often); then
        # bisection towards the blocked probe above it.
        probes, gap = [], 2
        while a + gap < n - 1:
            probes.append(a + gap)
            gap *= 2
        if a + 1 < n - 1:
            probes.append(n - 1)
        best, upper = None, None
        for j in reversed(probes):
            if free_to(j):
                best = j
                break
            upper = j
        if best is not None and upper is not None:
            lo, hi = best, upper
            rounds = 0
            while hi - lo > 1 and (jump_bisections is None or rounds < jump_bisections):
                rounds += 1
                mid = (lo + hi) // 2
                if free_to(mid):
                    lo = best = mid
                else:
                    hi = mid
        # A jump limited by a blocked one past it may graze what blocked that one: back off `margin`
        # states, or (standoff) until the line keeps `standoff` steps farther from the nearest blocked
        # state, and test it; with `safety` > 1 also the finer walk, backing off until one passes.
        above = [j for j in blocked if best is not None and j > best]
        if standoff:
            near = [min(above)] if above else []
        else:
            near = [best + d for d in range(1, int(margin) + 1) if best + d in blocked] if best is not None else []
        if margin and near and best > a + 1:
            back = best - _jump_backoff(points, a, best, near[0], blocked[near[0]], walker, distance, margin,
                                        standoff)
            # a jump already tested free a little further back costs nothing; the corner cuts recover the length
            known = [j for j in free if a + 1 < j <= back]
            if known and back - max(known) <= max(1, (best - a) // KNOWN_SLACK):
                back = max(known)
            for _ in range(SAFETY_RETRIES):
                if back <= a + 1 or free_to(back):
                    break
                back -= 1
            else:
                back = a + 1
            best = back if back > a + 1 else None
        while best is not None and best > a + 1 and safety > 1 and not walker.motion(points[a], points[best],
                                                                                       refine=safety)[0]:
            best -= 1
            while best > a + 1 and not free_to(best):
                best -= 1
        if best is None or best == a + 1:
            if adjacent_known:
                best = a + 1
                kept.append(best)
                a = best
                continue
            free, _ = walker.motion(points[a], points[a + 1])
            if not free:
                raise _BlockedInput(f"segment {a} -> {a + 1} of the input is blocked and no jump passes over it")
            best = a + 1
        checked.add((a, best))
        kept.append(best)
        a = best
    return kept


def _jump_backoff(points, a, best, jb, t, walker, distance, margin, standoff):
    """How many states the jump ``a -> best`` backs off: enough to pass ``standoff`` steps farther from the state
    that blocked ``a -> jb`` (at fraction ``t``) than ``a -> best`` does, at least ``margin``."""
    if not standoff:
        return int(margin)
    x, y = points[a], points[jb]
    g = y if t >= 1.0 else walker.interpolate(x, y, t)
    step = distance(x, y) / max(1, int(walker.segment_count(x, y)))

    def lines(m):
        return None if best - m <= a + 1 else line_distance(g, x, points[best - m], distance)

    return standoff_backoff(g, lines, standoff * step, margin)


class _Candidates:
    """Step 1's candidate states: the path's own, and grid states of its segments built on first use (a galloping
    search probes a few dozen of them; building every one cost an interpolation and a state each)."""

    __slots__ = ("states", "where", "segs", "interpolate")

    def __init__(self, states, where, segs, interpolate):
        self.states, self.where, self.segs, self.interpolate = states, where, segs, interpolate

    def __len__(self):
        return len(self.states)

    def __getitem__(self, u):
        x = self.states[u]
        if x is None:
            k, j = self.where[u]
            seg = self.segs[k]
            x = self.states[u] = self.interpolate(seg.x, seg.y, j / seg.n)
        return x


def _shortcut_round(path, segs, walker, distance, interpolate, segment_count, dense, safety, margin, *,
                    adjacent_known, jump_bisections=None, standoff=0.0):
    """Greedy galloping shortcuts over ``path``'s states and its segments' grid states every ``dense`` pieces.

    Returns the new ``(path, segs)``; a jump between neighbouring candidates
    is a piece of the segment both lie on, a longer one a new tested motion.
    """
    states, where = [], []                       # where[u] = (segment index, grid index)
    for k, seg in enumerate(segs):
        states.append(path[k])
        where.append((k, seg.i0))
        if dense:
            for j in range(seg.i0 + dense, seg.i1, dense):
                states.append(None)              # built when first used: most are never probed
                where.append((k, j))
    states.append(path[-1])
    where.append((len(segs), None))
    cand = _Candidates(states, where, segs, interpolate)
    kept = _greedy_shortcut(cand, walker, distance, set(), safety, adjacent_known=adjacent_known, margin=margin,
                            jump_bisections=jump_bisections, standoff=standoff)
    new_path, new_segs = [cand[kept[0]]], []
    for u, w in zip(kept[:-1], kept[1:]):
        (k, j), (k2, j2) = where[u], where[w]
        if w == u + 1:                           # a piece of segment k
            seg = segs[k]
            new_segs.append(Segment(seg.x, seg.y, seg.n, j, j2 if k2 == k else seg.i1, seg.origin))
        else:
            n_uw = max(1, int(segment_count(cand[u], cand[w])))
            new_segs.append(Segment(cand[u], cand[w], n_uw, 0, n_uw))
        new_path.append(cand[w])
    return new_path, new_segs


def taut_dropin(points, is_valid, interpolate, distance, segment_count, *, key=None,
                margin=MARGIN, tolerance=TOLERANCE, max_sweeps=None,
                bisections=BISECTIONS, max_checks=None, max_time=None, safety=SAFETY,
                rounds=ROUNDS, dense=None, jump_bisections=None,
                standoff=STANDOFF, min_gain=MIN_GAIN, long_tests=LONG_TESTS, check_motion=None,
                stats=None, probe=None, metric=True):
    """Shorten a valid path cheaply in validity calls; return the new list of states.

    ``points`` are the input states (start and goal are returned as the same
    objects). ``margin`` is in grid pieces (about one validator step each)
    and ``standoff`` in validator steps (0: back off ``margin`` only, and a
    jump only when the state right past it is blocked); ``min_gain`` is a
    share of the path's length (0: try every corner); ``long_tests`` the
    number of step 3's tests (0: none); ``safety`` the
    refinement of an extra walk on accepted motions (1: none);
    ``check_motion(a, b)``, when given, must also accept every motion (a
    non-discrete motion validator); ``probe(a, b, t)`` gives a state for one
    validity test only (a reused scratch state; default ``interpolate``).
    ``metric=False`` (the space is no metric space: Dubins) turns the
    standoff, whose distances to a line need one, into the ``margin`` alone,
    and makes the defaults of ``max_sweeps``, ``dense`` and
    ``jump_bisections`` (None) the ``NONMETRIC_*`` constants, else
    ``MAX_SWEEPS``, ``DENSE``, ``JUMP_BISECTIONS``; and it drops the cache
    (``key``) unless ``NONMETRIC_CACHE``. See the module docstring for the steps,
    budgets and what a colliding input gets (``ValueError``, or dropped).
    ``stats`` (a :class:`DropInStats`) is filled in.
    """
    stats = stats if stats is not None else DropInStats()
    if not metric:
        standoff = 0.0
    if max_sweeps is None:
        max_sweeps = MAX_SWEEPS if metric else NONMETRIC_MAX_SWEEPS
    if dense is None:
        dense = DENSE if metric else NONMETRIC_DENSE
    if jump_bisections is None:
        jump_bisections = JUMP_BISECTIONS if metric else NONMETRIC_JUMP_BISECTIONS
    if not metric and not NONMETRIC_CACHE:
        key = None
    budget = Budget(max_checks, max_time)
    walker = DiscreteWalker(is_valid, interpolate, segment_count, key, stats=stats, budget=budget,
                            check_motion=check_motion, probe=probe)
    points = list(points)
    n = len(points)
    if n < 3:
        return points
    budget.enforced = False                      # the input states are tested whatever the budget
    for i, x in enumerate(points):
        if not walker.valid(x):
            raise ValueError(f"state {i} of the input path is invalid")
    budget.enforced = True
    tally(stats, "input")
    input_length = _length(points, distance)
    # Step 1 runs over the input's states and, with `dense`, the grid states of its motions every
    # `dense` pieces; a jump between neighbours there is a piece of an input motion.
    n0 = [max(1, int(segment_count(points[s], points[s + 1]))) for s in range(n - 1)]
    segs = [Segment(points[s], points[s + 1], n0[s], 0, n0[s], "input") for s in range(n - 1)]
    path = list(points)
    try:
        try:
            path, segs = _shortcut_round(path, segs, walker, distance, interpolate, segment_count, dense, safety,
                                         margin, adjacent_known=False, jump_bisections=jump_bisections,
                                         standoff=standoff)
        except _BlockedInput:
            if not dense:
                raise
            # A piece between grid states of an input motion is walked on states of its own, which can
            # fall where the motion's own states did not (a valid input is not refused for that): step 1
            # again over the input's vertices only, where a piece is a whole input motion.
            path, segs = _shortcut_round(list(points), segs, walker, distance, interpolate, segment_count, 0, safety,
                                         margin, adjacent_known=False, jump_bisections=jump_bisections,
                                         standoff=standoff)
    except BudgetExhausted as stop:
        stats.stopped = str(stop)
        tally(stats, "jumps")
        return points                            # the input, unchanged (nothing verified beyond its states)
    tally(stats, "jumps")
    base = list(path)
    if _length(base, distance) > input_length:
        # A jump a -> c is no longer than a -> b -> c wherever the triangle inequality holds in the path's
        # direction (R^n, SE(2), and Dubins too: the curve through b is one way from a to c); the guard
        # stands for a space whose distance breaks it: the input is returned, never a longer path.
        stats.fallback = True
        return points
    current = _length(base, distance)
    try:
        for round_ in range(rounds):
            if round_:
                # shortcuts over the tightened path's states can leave its homotopy class for a shorter one
                path, segs = _shortcut_round(path, segs, walker, distance, interpolate, segment_count, dense,
                                             safety, margin, adjacent_known=True, jump_bisections=jump_bisections,
                                             standoff=standoff)
                current = _length(path, distance)
                tally(stats, "jumps")
            options = dict(margin=margin, bisections=bisections, safety=safety, standoff=standoff, min_gain=min_gain,
                           max_sweeps=max_sweeps, tolerance=tolerance)
            current = sweep_corners(path, segs, walker, interpolate, distance, segment_count, current, stats, **options)
            if long_tests and long_shortcuts(path, segs, walker, distance, segment_count, long_tests):
                current = sweep_corners(path, segs, walker, interpolate, distance, segment_count,
                                        _length(path, distance), stats, **options)
    except BudgetExhausted as stop:
        stats.stopped = str(stop)
    tally(stats, "cuts")
    # Step 3: the final gate on the pieces (mostly cache hits; the budget no longer applies).
    budget.enforced = False
    for k in range(len(path) - 1):
        if not segs[k].whole:
            x = path[k + 1]
            if not (walker.valid(x) and walker.motion(path[k], x)[0]):
                stats.fallback = True
                tally(stats, "gate")
                return base
    tally(stats, "gate")
    out = list(path)
    stats.segments = segs
    if _length(out, distance) > _length(base, distance):
        return base
    out[0], out[-1] = points[0], points[-1]
    return out
