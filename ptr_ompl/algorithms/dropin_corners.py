"""The drop-in algorithm's corner cutting (step 2) and long shortcuts between vertices, on grid states of tested motions.

:func:`sweep_corners` cuts every corner of a path between grid states of
its two legs (:func:`cut_corner`, with :func:`outer_probe` for merges),
backed off from the blocked cut by the standoff; :func:`long_shortcuts`
tests the motions between vertices that would save the most. Used by
:mod:`ptr_ompl.algorithms.taut_dropin` (see its docstring for the rules).
Nothing here knows about OMPL.
"""

from __future__ import annotations

import heapq

from .dropin_walker import Segment, line_distance, standoff_backoff, tally

__all__ = ["blocked_state", "cut_corner", "outer_probe", "sweep_corners", "long_shortcuts", "SAFETY_RETRIES",
           "MAX_BACKOFF"]

SAFETY_RETRIES = 3          # back-offs a cut tries after the first
MAX_BACKOFF = 64           # grid steps a merge's outer probe goes at most
CUT_GAIN = 1e-9            # share of the legs a cut must save to be tested (above rounding: a collinear cut saves 0)
_NO_GAIN = object()        # test()'s answer for a cut not worth testing
LONG_GAIN = 0.05           # share of the length a long shortcut must save (less is tightening: left to the cuts)


def blocked_state(p, q, walker, interpolate):
    """None if ``p`` and the motion ``p -> q`` are valid, else the first invalid state found."""
    if not walker.valid(p):
        return p
    free, t = walker.motion(p, q)
    if free:
        return None
    return q if t >= 1.0 else interpolate(p, q, t)


def cut_corner(a, v, b, left, right, walker, interpolate, distance, margin, bisections, safety, outer, standoff=0.0):
    """Step 2 at one vertex: None or ``(k, p, q)``, ``p`` and ``q`` ``k`` grid states from ``v`` along its legs.

    ``left`` carries ``a -> v`` and ``right`` ``v -> b``. The largest ``k``
    (which merges ``v`` away) is tried first, then ``k`` is bisected; the
    accepted ``k`` is backed off from the last blocked one by ``margin`` grid
    steps, or more: until its line lies ``standoff`` validator steps farther
    from the blocked state than the largest free cut's; and re-tested.
    """
    kmax = min(left.i1 - left.i0, right.i1 - right.i0)
    if kmax < 1:
        return None
    step = min(distance(left.x, left.y) / left.n, distance(right.x, right.y) / right.n)

    def points(k):
        p = a if k == left.i1 - left.i0 else interpolate(left.x, left.y, (left.i1 - k) / left.n)
        q = b if k == right.i1 - right.i0 else interpolate(right.x, right.y, (right.i0 + k) / right.n)
        return p, q

    def gains(p, q):
        # measured in the path's direction before any test: a cut no shorter than the legs it replaces
        # (in Dubins: a loop; in a metric space: collinear legs) is not worth its calls
        around = distance(p, v) + distance(v, q)
        return around - distance(p, q) > CUT_GAIN * around

    def test(k):
        p, q = points(k)
        return p, q, (blocked_state(p, q, walker, interpolate) if gains(p, q) else _NO_GAIN)

    p, q, hit = test(kmax)
    lo, hi = 0, kmax
    found = None
    if hit is _NO_GAIN:
        hit = None                               # no merge: bisect below it
    elif hit is None:
        # A merge has no blocked cut beyond it to back off from: probe the line a few grid steps
        # further out (into the neighbouring segments) and merge only if it is free too.
        m = int(margin)
        if margin and standoff:
            need = standoff * step
            while m < MAX_BACKOFF:
                probe = outer(m)
                if probe is None or 0.5 * (line_distance(probe[0], p, q, distance)
                                           + line_distance(probe[1], p, q, distance)) >= need:
                    break
                m += 1
        probe = outer(m) if margin else None
        if probe is not None:
            hit = blocked_state(probe[0], probe[1], walker, interpolate)
        if hit is None and (safety == 1 or walker.motion(p, q, refine=safety)[0]):
            return kmax, p, q
        lo, hi, found = kmax, kmax + 1, (kmax, p, q)
    rounds = 0
    while hi - lo > 1 and rounds < bisections:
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
    back = int(margin)
    if standoff and hit is not None and margin:
        def lines(m):
            if lo - m < 1:
                return None
            pm, qm = points(lo - m)
            return line_distance(hit, pm, qm, distance)

        back = standoff_backoff(hit, lines, standoff * step, margin)
    k = lo - back
    for k in range(k, max(0, k - SAFETY_RETRIES), -1):
        p, q = points(k)
        if gains(p, q) and walker.valid(p) and walker.valid(q) and walker.motion(p, q, refine=safety)[0]:
            return k, p, q
    return None


def outer_probe(path, segs, i, m, interpolate):
    """The merge at ``path[i]`` continued ``m`` grid steps past ``path[i - 1]`` and ``path[i + 1]``.

    On the shorter leg the end moves back along the segment before (after) it;
    on the longer leg further along that leg. At the path's start or goal
    that end stays (the probe turns about it); None when both do.
    """
    left, right = segs[i - 1], segs[i]
    kl, kr = left.i1 - left.i0, right.i1 - right.i0
    k = min(kl, kr)

    def beyond_left():
        if kl > k:
            j = left.i1 - k - m
            if j >= left.i0:
                return interpolate(left.x, left.y, j / left.n)
            m2 = left.i0 - j
        else:
            m2 = m
        if i - 2 < 0:
            return path[0]                       # the start stays: the probe turns about it
        s = segs[i - 2]
        return interpolate(s.x, s.y, max(s.i0, s.i1 - m2) / s.n)

    def beyond_right():
        if kr > k:
            j = right.i0 + k + m
            if j <= right.i1:
                return interpolate(right.x, right.y, j / right.n)
            m2 = j - right.i1
        else:
            m2 = m
        if i + 1 >= len(segs):
            return path[-1]
        s = segs[i + 1]
        return interpolate(s.x, s.y, min(s.i1, s.i0 + m2) / s.n)

    p, q = beyond_left(), beyond_right()
    if p is path[0] and q is path[-1]:
        return None
    return p, q


def sweep_corners(path, segs, walker, interpolate, distance, segment_count, current, stats, *, margin, bisections, safety,
            standoff, min_gain, max_sweeps, tolerance):
    """Step 2: up to ``max_sweeps`` sweeps of corner cuts over ``path`` (changed in place); returns its length."""
    for _ in range(max_sweeps):
        stats.sweeps += 1
        before = current
        i = 1
        while i < len(path) - 1:
            a, v, b = path[i - 1], path[i], path[i + 1]
            left, right = segs[i - 1], segs[i]
            if min_gain and distance(a, v) + distance(v, b) - distance(a, b) < min_gain * current:
                i += 1               # no cut here can gain what its tests would cost
                continue
            cut = cut_corner(a, v, b, left, right, walker, interpolate, distance, margin, bisections, safety,
                       lambda m, i=i: outer_probe(path, segs, i, m, interpolate), standoff=standoff)
            if cut is None:
                i += 1
                continue
            k, p, q = cut
            gain = distance(a, v) + distance(v, b) - distance(a, p) - distance(p, q) - distance(q, b)
            if gain <= 1e-12 * current:
                i += 1
                continue
            stats.cuts += 1
            n_pq = max(1, int(segment_count(p, q)))
            mid = Segment(p, q, n_pq, 0, n_pq, 'merge' if k == min(left.i1 - left.i0, right.i1 - right.i0) else 'cut')
            new_states, new_segs = [], []
            if p is not a:
                new_states.append(p)
                new_segs.append(Segment(left.x, left.y, left.n, left.i0, left.i1 - k, left.origin))
            new_segs.append(mid)
            if q is not b:
                new_states.append(q)
                new_segs.append(Segment(right.x, right.y, right.n, right.i0 + k, right.i1, right.origin))
            path[i:i + 1] = new_states
            segs[i - 1:i + 1] = new_segs
            current -= gain
            i += max(1, len(new_states))
        if before - current <= tolerance * before:
            break
        tally(stats, "cuts")
    return current


def long_shortcuts(path, segs, walker, distance, segment_count, tests):
    """Motions between vertices of ``path`` that would save the most, largest saving first, ``tests`` at most.

    A blocked one costs a few calls, a free one leaves the homotopy class
    the input and the greedy jumps stayed in. One that would save less than
    ``LONG_GAIN`` of the length is not tried: within one homotopy class a
    shortcut between vertices of a cut path only gives up the corners'
    standoff (measured: results clipping a box corner 33/120 at 0.01, 10/120
    at 0.05, 9/120 without long shortcuts). Changes ``path`` and ``segs`` in
    place; returns how many were taken.
    """
    taken = 0
    n = len(path)
    arc = [0.0]
    for k in range(n - 1):
        arc.append(arc[-1] + distance(path[k], path[k + 1]))
    need = LONG_GAIN * arc[-1]
    # Savings only shrink as the path shortens, so a saving computed once is an upper bound: a lazy
    # max-heap keyed on it, each popped pair's saving recomputed on today's path before it is tested.
    heap = []
    for i in range(n - 2):
        for j in range(i + 2, n):
            if arc[j] - arc[i] >= need:              # a pair spanning less cannot save enough
                saving = arc[j] - arc[i] - distance(path[i], path[j])
                if saving >= need:
                    heap.append((-saving, -i, -j, id(path[i]), id(path[j]), path[i], path[j]))
    heapq.heapify(heap)
    where = {id(x): k for k, x in enumerate(path)}
    while tests > 0 and heap:
        _, ni, nj, ia, ib, x, y = heapq.heappop(heap)     # ties: the later pair first, as a sort would
        if ia not in where or ib not in where:
            continue                                 # a vertex a shortcut taken has removed
        i, j = where[ia], where[ib]
        saving = arc[j] - arc[i] - distance(x, y)
        if saving < LONG_GAIN * arc[-1]:
            continue
        if heap and saving < -heap[0][0]:
            heapq.heappush(heap, (-saving, ni, nj, ia, ib, x, y))   # another pair may save more now
            continue
        tests -= 1
        if walker.motion(x, y)[0]:
            n_ij = max(1, int(segment_count(x, y)))
            path[i + 1:j] = []
            segs[i:j] = [Segment(x, y, n_ij, 0, n_ij, "long")]
            taken += 1
            arc = [0.0]
            for k in range(len(path) - 1):
                arc.append(arc[-1] + distance(path[k], path[k + 1]))
            where = {id(v): k for k, v in enumerate(path)}
    return taken
