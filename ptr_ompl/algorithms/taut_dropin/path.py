"""The path as TautDropIn holds it: its states and, for each segment, the tested motion it lies on.

**Grid states.** Every path segment lies on a tested motion ``x -> y`` cut
into ``n = segment_count(x, y)`` pieces (a :class:`Segment`), and its end
states are grid states ``interpolate(x, y, i / n)`` of it. A piece between
grid states ``i0 < i1`` has ``validSegmentCount == i1 - i0`` (pieces are no
longer than the validator's step), so OMPL tests it on the motion's own
states: checking it again is a cache hit, and cutting a path at grid states
never creates an untested motion. :class:`SegmentPath` keeps the states and
segments together and does what the steps do to them: the grid states the
greedy jumps run over (:class:`GridStates`), a corner's cut, a long
shortcut, a merge's outer probe. Nothing here knows about OMPL.
"""

from __future__ import annotations

__all__ = ["Segment", "SegmentPath", "GridStates", "path_length"]


def path_length(states, distance):
    """The length of the path through ``states`` in ``distance``, in the path's direction."""
    return sum(distance(states[i], states[i + 1]) for i in range(len(states) - 1))


class Segment:
    """A path segment lying on a tested motion ``x -> y`` (``n`` pieces): from grid index ``i0`` to ``i1``.

    ``x``, ``y`` are the tested motion's end states; the segment's own end
    states are its grid states ``interpolate(x, y, i / n)`` (the objects are
    passed in, never recomputed). A piece of a tested motion cut at its grid
    states is tested by OMPL's validator on (up to rounding) the same states
    the motion's test used: its ``validSegmentCount`` is ``i1 - i0``.
    """

    __slots__ = ("x", "y", "n", "i0", "i1")

    def __init__(self, x, y, n, i0, i1):
        self.x, self.y, self.n, self.i0, self.i1 = x, y, n, i0, i1

    @classmethod
    def motion(cls, x, y, segment_count):
        """The whole motion ``x -> y``, in the validator's ``segment_count(x, y)`` pieces (at least one)."""
        n = max(1, int(segment_count(x, y)))
        return cls(x, y, n, 0, n)

    @property
    def whole(self):
        """Whether the segment is its whole motion (then a test of it is a test of that motion)."""
        return self.i0 == 0 and self.i1 == self.n

    @property
    def pieces(self):
        """How many of its motion's pieces the segment spans."""
        return self.i1 - self.i0

    def piece(self, i0, i1):
        """The part of this segment's motion from grid index ``i0`` to ``i1``."""
        return Segment(self.x, self.y, self.n, i0, i1)

    def state(self, i, interpolate):
        """A new grid state ``i`` of the motion (``interpolate(x, y, i / n)``)."""
        return interpolate(self.x, self.y, i / self.n)


class SegmentPath:
    """The path's ``states`` and its ``segs`` (``segs[k]`` carries ``states[k] -> states[k + 1]``), changed in place."""

    __slots__ = ("states", "segs")

    def __init__(self, states, segs):
        self.states, self.segs = states, segs

    @classmethod
    def of_input(cls, points, segment_count):
        """The input path: each segment a whole input motion (tested as far as the output keeps it)."""
        return cls(list(points), [Segment.motion(a, b, segment_count) for a, b in zip(points[:-1], points[1:])])

    def __len__(self):
        return len(self.states)

    def copy(self):
        """A path of the same states and segments that this one's changes in place leave alone."""
        return SegmentPath(list(self.states), list(self.segs))

    def length(self, distance):
        return path_length(self.states, distance)

    def grid_states(self, dense, interpolate):
        """The greedy jumps' candidates: the path's states and its segments' grid states every ``dense`` pieces."""
        return GridStates(self, dense, interpolate)

    def cut(self, i, k, p, q, mid):
        """Replace the corner at ``states[i]`` by ``p -> q`` (``mid``), ``k`` grid pieces from it on both legs.

        ``p`` (``q``) is the leg's far end when ``k`` spans that leg, and the
        leg is then gone. Returns how many states replace ``states[i]``.
        """
        left, right = self.segs[i - 1], self.segs[i]
        states, segs = [], []
        if p is not self.states[i - 1]:
            states.append(p)
            segs.append(left.piece(left.i0, left.i1 - k))
        segs.append(mid)
        if q is not self.states[i + 1]:
            states.append(q)
            segs.append(right.piece(right.i0 + k, right.i1))
        self.states[i:i + 1] = states
        self.segs[i - 1:i + 1] = segs
        return len(states)

    def shortcut(self, i, j, seg):
        """Replace the states between ``states[i]`` and ``states[j]`` by one segment ``seg`` between them."""
        self.states[i + 1:j] = []
        self.segs[i:j] = [seg]

    def outer_probe(self, i, m, interpolate):
        """The merge at ``states[i]`` continued ``m`` grid steps past ``states[i - 1]`` and ``states[i + 1]``.

        On the shorter leg the end moves back along the segment before (after)
        it; on the longer leg further along that leg. At the path's start or
        goal that end stays (the probe turns about it); None when both do.
        """
        path, segs = self.states, self.segs
        left, right = segs[i - 1], segs[i]
        kl, kr = left.pieces, right.pieces
        k = min(kl, kr)

        def beyond_left():
            if kl > k:
                j = left.i1 - k - m
                if j >= left.i0:
                    return left.state(j, interpolate)
                m2 = left.i0 - j
            else:
                m2 = m
            if i - 2 < 0:
                return path[0]                       # the start stays: the probe turns about it
            s = segs[i - 2]
            return s.state(max(s.i0, s.i1 - m2), interpolate)

        def beyond_right():
            if kr > k:
                j = right.i0 + k + m
                if j <= right.i1:
                    return right.state(j, interpolate)
                m2 = j - right.i1
            else:
                m2 = m
            if i + 1 >= len(segs):
                return path[-1]
            s = segs[i + 1]
            return s.state(min(s.i1, s.i0 + m2), interpolate)

        p, q = beyond_left(), beyond_right()
        if p is path[0] and q is path[-1]:
            return None
        return p, q


class GridStates:
    """The greedy jumps' candidate states: a path's own, and grid states of its segments every ``dense`` pieces.

    A grid state is built on first use (a galloping search probes a few dozen
    of them; building every one cost an interpolation and a state each).
    Index it like a list; :meth:`path` turns the indices the jumps kept into
    the new path.
    """

    __slots__ = ("states", "where", "segs", "interpolate")

    def __init__(self, path, dense, interpolate):
        states, where = [], []                       # where[u] = (segment index, grid index)
        for k, seg in enumerate(path.segs):
            states.append(path.states[k])
            where.append((k, seg.i0))
            if dense:
                for j in range(seg.i0 + dense, seg.i1, dense):
                    states.append(None)              # built when first used: most are never probed
                    where.append((k, j))
        states.append(path.states[-1])
        where.append((len(path.segs), None))
        self.states, self.where, self.segs, self.interpolate = states, where, path.segs, interpolate

    def __len__(self):
        return len(self.states)

    def __getitem__(self, u):
        x = self.states[u]
        if x is None:
            k, j = self.where[u]
            x = self.states[u] = self.segs[k].state(j, self.interpolate)
        return x

    def path(self, kept, segment_count):
        """The path through the candidates ``kept`` (indices, in order).

        A jump between neighbouring candidates is a piece of the segment both
        lie on, a longer one a new tested motion.
        """
        states, segs = [self[kept[0]]], []
        for u, w in zip(kept[:-1], kept[1:]):
            (k, j), (k2, j2) = self.where[u], self.where[w]
            if w == u + 1:                           # a piece of segment k
                seg = self.segs[k]
                segs.append(seg.piece(j, j2 if k2 == k else seg.i1))
            else:
                segs.append(Segment.motion(self[u], self[w], segment_count))
            states.append(self[w])
        return SegmentPath(states, segs)
