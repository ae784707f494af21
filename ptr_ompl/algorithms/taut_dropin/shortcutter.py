"""The shortcutter: TautDropIn's steps on one path, in order, one method each; and :func:`taut_dropin`.

Every motion is tested by the walk (:class:`~.walk.DiscreteWalker`: OMPL's
discrete validator's own states, cached), every path segment lies on a
tested motion (:mod:`.path`: grid states), and the numbers come from a
:class:`~.schedule.Schedule`. The steps (:class:`Shortcutter`, methods of the
same names):

1. **Input states.** Every input state is tested (one call each, whatever
   the budget); input motions are tested only as far as the output keeps
   them (lazy validation).
2. **Greedy galloping jumps** over the input's states and the grid states of
   its motions (every ``dense`` pieces). From an anchor ``a`` the probes
   ``a + 2, a + 4, a + 8, ...`` and the last state are tested farthest first
   until one is free (a blocked probe costs a few calls, a free one its
   length, so the search pays for one free motion, not for every doubling;
   a free far probe jumps to the other side of an obstacle), then
   ``jump_bisections`` rounds of bisection towards the blocked probe above.
3. **Corner cuts.** At every interior vertex ``v`` (legs to ``a`` and ``b``)
   the corner is cut by the motion between the grid states ``k`` pieces from
   ``v`` on both legs; the largest ``k`` first (it merges ``v`` away;
   accepted only if the same cut continued further out, into the
   neighbouring segments, is free too), else ``k`` is bisected
   (``bisections`` rounds). Only that short motion is tested, never the
   legs. A corner whose merge would gain less than ``min_gain`` times the
   path's length is left alone (its tests would cost more than it can give).
   ``max_sweeps`` sweeps at most, fewer when one gains less than
   ``tolerance``.
4. **Long shortcuts.** The motions between two vertices of the path that
   would save the most (at least ``long_gain`` of the length) are tested,
   largest saving first, ``long_tests`` at most (a blocked one costs a few
   calls): a free one leaves the homotopy class that the input and the
   greedy jumps stayed in (an RRT path around the far side of an obstacle);
   then step 3 again.
5. **Final gate.** The pieces the path keeps are tested (their own walks:
   the motion's grid states up to rounding). A refused piece is split at its
   motion's middle grid state and the halves tested again; a refused piece
   of one grid step gives way to the stretch of step 2's path between the
   nearest states both paths share. Every cut that passes is kept; the
   result is never longer than the path of step 2.

Where the last corner sweep still gained more than ``round_gain`` of the
length (the cuts had not converged), steps 2-4 run again over the cut path
(``rounds`` at most): the jumps over its grid states, without bisection
(``round_bisections``), give the cuts new corners; that jump path is then the
final gate's fallback. The round is kept only where it saved more than
``round_keep`` of the length.

In steps 2 and 3 every motion limited by a blocked one backs off by the
standoff (:mod:`.standoff`, the safety rule). ``recheck`` > 1 adds a walk on
``recheck`` times as many states to every accepted motion (off by default: on
the generated mazes it cost more calls than simplifyMax's total and still
collided at 10x in every result; the standoff did not). A second round of
steps 2-4 runs only where the cuts had not converged: run on every path it
cost 1.02x simplifyMax's calls on a Panda query and gained 0-1% there.

Budget (validity calls, and seconds): when it runs out, the search stops (in
step 2: the input is returned unchanged, once every input motion has been
tested, whatever the budget; later: the path so far); the final gate still
runs, so the result is always valid. Colliding input: an invalid
input state raises ``ValueError``; a blocked input motion that no jump passes
over raises ``ValueError``; one that a tested jump passes over is dropped and
the result is valid. A valid input is never refused: where a piece between
two grid states of an input motion fails on states of its own (its walk need
not hit the motion's states), step 2 runs again over the input's vertices only.
"""

from __future__ import annotations

import heapq
from collections.abc import Callable, Hashable, Iterable
from dataclasses import replace
from typing import TypeVar

from ..budget import Budget, Exhausted
from ..options import check_int
from ..stats import Stats
from ...errors import ParameterError
from .path import Segment, SegmentPath, path_length
from .schedule import METRIC, Schedule
from .standoff import line_distance, standoff_backoff
from .walk import DiscreteWalker

S = TypeVar("S")     # a state: whatever the caller's is_valid, interpolate and distance take

__all__ = ["Shortcutter", "taut_dropin"]

_NO_GAIN = object()        # a corner cut's test answer for a cut not worth testing


class _BlockedInput(ValueError):
    """Step 2 found a piece of the input it could neither pass over nor walk."""


class Shortcutter:
    """TautDropIn's steps on the input ``points``: :meth:`run` calls them in order.

    ``walker`` tests the motions (and counts into its ``stats``), ``distance``
    is the space's metric, ``schedule`` a :class:`~.schedule.Schedule`,
    ``recheck`` the refinement of an extra walk on accepted motions (1: none).
    ``path`` is the :class:`~.path.SegmentPath` the steps change, at first
    the input's (each segment a whole input motion).
    """

    def __init__(self, points, walker, distance, schedule=METRIC, recheck=1):
        self.points = points
        self.walker = walker
        self.interpolate, self.segment_count = walker.interpolate, walker.segment_count
        self.distance = distance
        self.schedule = schedule
        self.recheck = recheck
        self.stats, self.counts = walker.stats, walker.counts
        self.path = SegmentPath.of_input(points, self.segment_count)
        self.sweep_gain = 0.0      # share of the length the last corner sweep gained
        self.fallback = None       # step 2's path, or the last round's jumps: the final gate's fallback

    def run(self):
        """Steps 1 to 5; the shortened path's states (``points`` itself when nothing was gained)."""
        points, distance = self.points, self.distance
        self.input_states()
        input_length = path_length(points, distance)
        try:
            self.greedy_jumps()
        except Exhausted:
            self.stats.stopped = self.walker.budget.stopped
            self._tally("jumps")
            self.input_motions()                     # the input is the result: every motion of it tested
            return points
        self._tally("jumps")
        base = self.path.copy()                      # the first pass, every motion tested
        if base.length(distance) > input_length:
            # A jump a -> c is no longer than a -> b -> c wherever the triangle inequality holds in the path's
            # direction (R^n, SE(2), and Dubins too: the curve through b is one way from a to c); the guard
            # stands for a space whose distance breaks it: the input is returned, never a longer path.
            self.counts.fallback = True
            return points
        self.fallback = base                         # the gate's: the last round's jumps
        try:
            self.cuts(base.length(distance))
            for _ in range(self.schedule.rounds - 1):
                if not self.next_round():
                    break
        except Exhausted:
            self.stats.stopped = self.walker.budget.stopped
        self._tally("cuts")                          # steps 3 and 4, and any next round
        return self.final_gate(self.fallback)

    def cuts(self, length):
        """Steps 3 and 4 over the path (of ``length``): the corner cuts, then the long shortcuts and, where one
        was taken, the corner cuts again."""
        self.corner_cuts(length)
        if self.schedule.long_tests and self.long_shortcuts():
            self.corner_cuts(self.path.length(self.distance))

    def _tally(self, phase):
        """Charge the validity calls made since the last tally to ``phase`` in ``phase_calls``."""
        phases = self.counts.phase_calls
        phases[phase] = phases.get(phase, 0) + self.stats.validity_calls - sum(phases.values())

    # -- 1. input states ----------------------------------------------------------------------------------

    def input_states(self):
        """Step 1: test every input state, whatever the budget; ValueError names the first invalid one."""
        walker = self.walker
        walker.under_budget = False
        for i, x in enumerate(self.points):
            if not walker.valid(x):
                raise ValueError(f"state {i} of the input path is invalid")
        walker.under_budget = True
        self._tally("input")

    def input_motions(self):
        """When the budget ran out in step 2: test every input motion, whatever the budget (the input is returned
        as it is, and every motion of a returned path has been tested); ValueError names the first blocked one."""
        walker, points = self.walker, self.points
        walker.under_budget = False
        for i in range(len(points) - 1):
            if not walker.motion(points[i], points[i + 1])[0]:
                raise ValueError(f"motion {i} -> {i + 1} of the input path is invalid (the budget ran out before "
                                 "a shortcut could pass over it)")
        self._tally("input motions")

    # -- 2. greedy galloping jumps ------------------------------------------------------------------------

    def greedy_jumps(self):
        """Step 2: greedy galloping jumps over the path's states and its grid states every ``dense`` pieces."""
        self.stats.passes += 1
        dense = self.schedule.dense
        try:
            self.path = self._jump_round(self.path, dense)
        except _BlockedInput:
            if not dense:
                raise
            # A piece between grid states of an input motion is walked on states of its own, which can
            # fall where the motion's own states did not (a valid input is not refused for that): the
            # jumps again over the input's vertices only, where a piece is a whole input motion.
            self.path = self._jump_round(self.path, 0)

    def _jump_round(self, path, dense):
        """The path the greedy jumps make over ``path``'s candidates (:class:`~.path.GridStates`)."""
        cand = path.grid_states(dense, self.interpolate)
        kept, a = [0], 0
        while a < len(cand) - 1:
            a = self._jump_from(cand, a)
            kept.append(a)
        return cand.path(kept, self.segment_count)

    def _jump_from(self, cand, a):
        """Where the jump from candidate ``a`` lands (``a + 1`` at least).

        Raises ``_BlockedInput`` (a ValueError) when not even ``a -> a + 1``
        is free: the input collides there and nothing jumps over it.
        """
        walker, schedule, n = self.walker, self.schedule, len(cand)
        blocked = {}                     # index -> fraction of the blocked state along a -> index
        free = set()

        def free_to(j):
            ok, t = walker.motion(cand[a], cand[j])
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
            while hi - lo > 1 and rounds < schedule.jump_bisections:
                rounds += 1
                mid = (lo + hi) // 2
                if free_to(mid):
                    lo = best = mid
                else:
                    hi = mid
        # The standoff: a jump limited by a blocked one past it may graze what blocked that one: back off
        # `margin` states, or until the line keeps `standoff` steps farther from the nearest blocked state,
        # and test it.
        margin = schedule.margin
        above = [j for j in blocked if best is not None and j > best]
        if schedule.standoff:
            near = [min(above)] if above else []
        else:
            near = [best + d for d in range(1, margin + 1) if best + d in blocked] if best is not None else []
        if margin and near and best > a + 1:
            back = best - self._jump_backoff(cand, a, best, near[0], blocked[near[0]])
            # a jump already tested free a little further back costs nothing; the corner cuts recover the length
            known = [j for j in free if a + 1 < j <= back]
            if known and back - max(known) <= max(1, (best - a) // schedule.known_slack):
                back = max(known)
            for _ in range(schedule.retries):
                if back <= a + 1 or free_to(back):
                    break
                back -= 1
            else:
                back = a + 1
            best = back if back > a + 1 else None
        # `recheck` > 1: the finer walk too, backing off until one passes
        recheck = self.recheck
        while best is not None and best > a + 1 and recheck > 1 and not walker.motion(cand[a], cand[best],
                                                                                         refine=recheck)[0]:
            best -= 1
            while best > a + 1 and not free_to(best):
                best -= 1
        if best is None or best == a + 1:
            if not walker.motion(cand[a], cand[a + 1])[0]:
                raise _BlockedInput(f"segment {a} -> {a + 1} of the input is blocked and no jump passes over it")
            best = a + 1
        return best

    def _jump_backoff(self, cand, a, best, jb, t):
        """How many states the jump ``a -> best`` backs off: enough to pass ``standoff`` steps farther from the state
        that blocked ``a -> jb`` (at fraction ``t``) than ``a -> best`` does, at least ``margin``."""
        schedule, distance = self.schedule, self.distance
        if not schedule.standoff:
            return schedule.margin
        x, y = cand[a], cand[jb]
        g = y if t >= 1.0 else self.interpolate(x, y, t)
        step = distance(x, y) / max(1, int(self.segment_count(x, y)))

        def lines(m):
            return None if best - m <= a + 1 else line_distance(g, x, cand[best - m], distance)

        return standoff_backoff(g, lines, schedule.standoff * step, schedule.margin)

    # -- 3. corner cuts -----------------------------------------------------------------------------------

    def corner_cuts(self, current):
        """Step 3: up to ``max_sweeps`` sweeps of corner cuts over the path of length ``current``; its new length."""
        schedule, distance, path = self.schedule, self.distance, self.path
        states = path.states                         # changed in place by path.cut
        for _ in range(schedule.max_sweeps):
            self.counts.sweeps += 1
            self.stats.passes += 1
            before = current
            i = 1
            while i < len(states) - 1:
                a, v, b = states[i - 1], states[i], states[i + 1]
                if schedule.min_gain and distance(a, v) + distance(v, b) - distance(a, b) < schedule.min_gain * current:
                    i += 1               # no cut here can gain what its tests would cost
                    continue
                cut = self._cut_corner(i)
                if cut is None:
                    i += 1
                    continue
                k, p, q = cut
                gain = distance(a, v) + distance(v, b) - distance(a, p) - distance(p, q) - distance(q, b)
                if gain <= 1e-12 * current:          # rounding, not a gain
                    i += 1
                    continue
                self.counts.cuts += 1
                added = path.cut(i, k, p, q, Segment.motion(p, q, self.segment_count))
                current -= gain
                i += max(1, added)
            self.sweep_gain = (before - current) / before if before > 0 else 0.0
            if before - current <= schedule.tolerance * before:
                break
        return current

    # -- a next round of steps 2-4 --------------------------------------------------------------------------

    def next_round(self):
        """Steps 2-4 again over the cut path, where the last corner sweep still gained more than ``round_gain``.

        The jumps run over the cut path's grid states (``round_bisections``
        rounds of bisection), then the corner cuts and long shortcuts. The
        new jumps' path becomes the final gate's fallback (its motions are
        tested, and it is no longer than the cut path). The round is kept
        only if it saved more than ``round_keep`` of the length: its jumps
        run between states that already hug the obstacles, and their free
        motions graze corners the standoff does not see (a box's detours,
        the safety test: 42 of 120 results clip with every round kept, 13
        with one round). False when no round was kept.
        """
        schedule, distance = self.schedule, self.distance
        if self.sweep_gain <= schedule.round_gain or len(self.path) < 3:
            return False
        current = self.path.length(distance)
        self.schedule = replace(schedule, jump_bisections=schedule.round_bisections)
        try:
            again = self._jump_round(self.path, schedule.dense)
        except _BlockedInput:            # a piece of the cut path failed its own walk: the path stands
            return False
        finally:
            self.schedule = schedule
        length = again.length(distance)
        if length >= current:
            return False
        kept, fallback = self.path.copy(), self.fallback
        self.path = again
        self.fallback = again.copy()
        self.sweep_gain = 0.0
        self.cuts(length)
        if self.path.length(distance) > (1.0 - schedule.round_keep) * current:
            self.path, self.fallback = kept, fallback     # too little for its new tight motions: the path stands
            return False
        self.counts.rounds += 1
        return True

    def _cut_corner(self, i):
        """The cut of the corner at vertex ``i``: None or ``(k, p, q)``, ``p`` and ``q`` ``k`` grid states from it along its legs.

        The largest ``k`` (which merges the vertex away) is tried first, then
        ``k`` is bisected; the accepted ``k`` is backed off from the last
        blocked one by ``margin`` grid steps, or more: until its line lies
        ``standoff`` validator steps farther from the blocked state than the
        largest free cut's; and re-tested.
        """
        schedule, distance, interpolate, walker = self.schedule, self.distance, self.interpolate, self.walker
        margin, standoff, recheck = schedule.margin, schedule.standoff, self.recheck
        a, v, b = self.path.states[i - 1], self.path.states[i], self.path.states[i + 1]
        left, right = self.path.segs[i - 1], self.path.segs[i]
        kmax = min(left.pieces, right.pieces)
        if kmax < 1:
            return None
        step = min(distance(left.x, left.y) / left.n, distance(right.x, right.y) / right.n)

        def points(k):
            p = a if k == left.pieces else left.state(left.i1 - k, interpolate)
            q = b if k == right.pieces else right.state(right.i0 + k, interpolate)
            return p, q

        def gains(p, q):
            # measured in the path's direction before any test: a cut no shorter than the legs it replaces
            # (in Dubins: a loop; in a metric space: collinear legs) is not worth its calls
            around = distance(p, v) + distance(v, q)
            return around - distance(p, q) > schedule.cut_gain * around

        def test(k):
            p, q = points(k)
            return p, q, (self._blocked_state(p, q) if gains(p, q) else _NO_GAIN)

        p, q, hit = test(kmax)
        lo, hi = 0, kmax
        found = None
        if hit is _NO_GAIN:
            hit = None                               # no merge: bisect below it
        elif hit is None:
            # A merge has no blocked cut beyond it to back off from: probe the line a few grid steps
            # further out (into the neighbouring segments) and merge only if it is free too.
            m = margin
            if margin and standoff:
                need = standoff * step
                while m < schedule.max_backoff:
                    probe = self.path.outer_probe(i, m, interpolate)
                    if probe is None or 0.5 * (line_distance(probe[0], p, q, distance)
                                               + line_distance(probe[1], p, q, distance)) >= need:
                        break
                    m += 1
            probe = self.path.outer_probe(i, m, interpolate) if margin else None
            if probe is not None:
                hit = self._blocked_state(probe[0], probe[1])
            if hit is None and (recheck == 1 or walker.motion(p, q, refine=recheck)[0]):
                return kmax, p, q
            lo, hi, found = kmax, kmax + 1, (kmax, p, q)
        rounds = 0
        while hi - lo > 1 and rounds < schedule.bisections:
            rounds += 1
            mid = (lo + hi) // 2
            p, q, blocked_at = test(mid)
            if blocked_at is None:
                lo, found = mid, (mid, p, q)
            elif blocked_at is _NO_GAIN:
                hi = mid
            else:
                hi, hit = mid, blocked_at
        if found is None:
            return None
        back = margin
        if standoff and hit is not None and margin:
            def lines(m):
                if lo - m < 1:
                    return None
                pm, qm = points(lo - m)
                return line_distance(hit, pm, qm, distance)

            back = standoff_backoff(hit, lines, standoff * step, margin)
        k = lo - back
        for k in range(k, max(0, k - schedule.retries), -1):
            p, q = points(k)
            if gains(p, q) and walker.valid(p) and walker.valid(q) and walker.motion(p, q, refine=recheck)[0]:
                return k, p, q
        return None

    def _blocked_state(self, p, q):
        """None if ``p`` and the motion ``p -> q`` are valid, else the first invalid state found."""
        walker = self.walker
        if not walker.valid(p):
            return p
        free, t = walker.motion(p, q)
        if free:
            return None
        return q if t >= 1.0 else self.interpolate(p, q, t)

    # -- 4. long shortcuts --------------------------------------------------------------------------------

    def long_shortcuts(self):
        """Step 4: the motions between vertices that would save the most, largest saving first; how many were taken.

        At most ``long_tests`` are tested. A blocked one costs a few calls, a
        free one leaves the homotopy class the input and the greedy jumps
        stayed in. One that would save less than ``long_gain`` of the length
        is not tried: within one homotopy class a shortcut between vertices of
        a cut path only gives up the corners' standoff.
        """
        distance, path, walker = self.distance, self.path, self.walker
        long_gain, tests = self.schedule.long_gain, self.schedule.long_tests
        states = path.states
        taken = 0
        n = len(states)
        arc = [0.0]
        for k in range(n - 1):
            arc.append(arc[-1] + distance(states[k], states[k + 1]))
        need = long_gain * arc[-1]
        # Savings only shrink as the path shortens, so a saving computed once is an upper bound: a lazy
        # max-heap keyed on it, each popped pair's saving recomputed on today's path before it is tested.
        heap = []
        for i in range(n - 2):
            for j in range(i + 2, n):
                if arc[j] - arc[i] >= need:              # a pair spanning less cannot save enough
                    saving = arc[j] - arc[i] - distance(states[i], states[j])
                    if saving >= need:
                        heap.append((-saving, -i, -j, id(states[i]), id(states[j]), states[i], states[j]))
        heapq.heapify(heap)
        where = {id(x): k for k, x in enumerate(states)}
        while tests > 0 and heap:
            _, ni, nj, ia, ib, x, y = heapq.heappop(heap)     # ties: the later pair first, as a sort would
            if ia not in where or ib not in where:
                continue                                 # a vertex a shortcut taken has removed
            i, j = where[ia], where[ib]
            saving = arc[j] - arc[i] - distance(x, y)
            if saving < long_gain * arc[-1]:
                continue
            if heap and saving < -heap[0][0]:
                heapq.heappush(heap, (-saving, ni, nj, ia, ib, x, y))   # another pair may save more now
                continue
            tests -= 1
            if walker.motion(x, y)[0]:
                path.shortcut(i, j, Segment.motion(x, y, self.segment_count))
                taken += 1
                arc = [0.0]
                for k in range(len(states) - 1):
                    arc.append(arc[-1] + distance(states[k], states[k + 1]))
                where = {id(v): k for k, v in enumerate(states)}
        return taken

    # -- 5. final gate ------------------------------------------------------------------------------------

    def final_gate(self, base):
        """Step 5: test the pieces the path keeps, whatever the budget, and keep every cut that passes; the path.

        ``base`` is the path of step 2 (a :class:`~.path.SegmentPath` whose
        every segment was walked as its own motion). A piece that is not a
        whole tested motion (the cuts leave them) is tested as OMPL would
        test it: on states of its own, equal to its motion's grid states up
        to rounding. A refused piece is split at its motion's middle grid
        state (on the same tested motion: no longer, a new state) and both
        halves tested again; a refused piece of one grid step gives way to
        ``base``'s stretch between the nearest states the path still shares
        with ``base`` (valid, and no longer: the cuts inside a stretch only
        shortened it). The result is never longer than ``base``; the start
        and goal are the input's.
        """
        walker, distance, interpolate, counts = self.walker, self.distance, self.interpolate, self.counts
        states, segs = self.path.states, self.path.segs
        walker.under_budget = False
        tested = {id(seg) for seg in base.segs}      # walked as their own motions by the jumps
        shared = {id(x): u for u, x in enumerate(base.states)}
        k = 0
        while k < len(segs):
            seg = segs[k]
            if seg.whole or id(seg) in tested or (walker.valid(states[k + 1])
                                                   and walker.motion(states[k], states[k + 1])[0]):
                k += 1
            elif seg.pieces > 1:
                # its own walk refused it (states off the motion's by rounding, or another segment count):
                # the two halves lie on the same tested motion, and one grid step walks its end state only
                counts.gate_splits += 1
                m = (seg.i0 + seg.i1) // 2
                states.insert(k + 1, seg.state(m, interpolate))
                segs[k:k + 1] = [seg.piece(seg.i0, m), seg.piece(m, seg.i1)]
            else:
                counts.gate_restores += 1
                i, j = k, k + 1
                while id(states[i]) not in shared:
                    i -= 1
                while id(states[j]) not in shared:
                    j += 1
                u, w = shared[id(states[i])], shared[id(states[j])]
                states[i + 1:j] = base.states[u + 1:w]
                segs[i:j] = base.segs[u:w]
                k = i + (w - u)                      # base's segments: tested
        self._tally("gate")
        out = list(states)
        if path_length(out, distance) > base.length(distance):
            counts.fallback = True
            out = list(base.states)
        out[0], out[-1] = self.points[0], self.points[-1]
        return out


def taut_dropin(points: Iterable[S], is_valid: Callable[[S], bool], interpolate: Callable[[S, S, float], S],
                distance: Callable[[S, S], float], segment_count: Callable[[S, S], int], *,
                schedule: Schedule = METRIC, recheck: int = 1, key: Callable[[S], Hashable] | None = None,
                budget: Budget | None = None, stats: Stats | None = None,
                check_motion: Callable[[S, S], bool] | None = None, probe: Callable[[S, S, float], S] | None = None,
                linear: bool = False) -> list[S]:
    """Shorten a valid path cheaply in validity calls; return the new list of states.

    ``points`` are the input states (start and goal are returned as the same
    objects). The caller supplies, for opaque states: ``is_valid(x)``, the
    user's validity checker (the only thing that costs); ``interpolate(a, b,
    t)``, a new state on the space's geodesic; ``distance(a, b)``, the
    space's metric; ``segment_count(a, b)``, how many pieces a discrete motion
    validator cuts ``a -> b`` into (OMPL's ``validSegmentCount``); ``key(x)``,
    a hashable key of a state's values (None: no cache; the cache is off
    anyway where ``schedule.cache`` is False).

    ``schedule`` (a :class:`~.schedule.Schedule`: :data:`~.schedule.METRIC`,
    or :data:`~.schedule.NONMETRIC` where the space is no metric space)
    gives the steps' numbers; ``recheck`` (an integer >= 1) walks every
    accepted motion also on ``recheck`` times the validator's states;
    ``budget`` (a :class:`~ptr_ompl.algorithms.budget.Budget` in unit
    ``max_calls``) bounds the validity calls and seconds; ``stats`` (a
    :class:`~ptr_ompl.algorithms.stats.Stats`) is filled in: ``checks``,
    ``validity_calls``, ``passes`` (1 + the corner sweeps), ``stopped`` and
    ``extras`` (:class:`~ptr_ompl.algorithms.stats.DropInCounts`).
    ``check_motion(a, b)``, when given, must also accept every motion (a
    non-discrete motion validator); ``probe(a, b, t)`` gives a state for one
    validity test only (a reused scratch state; default ``interpolate``);
    ``linear=True`` promises ``interpolate`` is ``a + (b - a) * t`` on tuples
    of floats (:class:`~.walk.DiscreteWalker`: the walk computes its probes). See
    the module docstring for the steps, budgets and what a colliding input
    gets (``ValueError``, or dropped).
    """
    recheck = check_int(recheck, "recheck", 1)
    budget = budget if budget is not None else Budget(unit="max_calls")
    if budget.unit != "max_calls":
        raise ParameterError(f"taut_dropin counts validity calls: its budget's unit is max_calls, not {budget.unit}")
    stats = stats if stats is not None else Stats()
    walker = DiscreteWalker(is_valid, interpolate, segment_count, key if schedule.cache else None, stats=stats,
                            budget=budget, check_motion=check_motion, probe=probe, linear=linear)
    points = list(points)
    if len(points) < 3:
        return points
    return Shortcutter(points, walker, distance, schedule, recheck).run()
