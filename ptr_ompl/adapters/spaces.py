"""What a state space offers, read once: its promises (symmetry, metric) and how to read and write its states.

OMPL says what each space offers (``hasSymmetricDistance()``,
``hasSymmetricInterpolate()``, ``isMetricSpace()``): all three are False for
``DubinsStateSpace``, whose motion ``a -> b`` is another curve than ``b -> a``
and whose distance breaks the triangle inequality; True for R^n, SO(2), SE(2),
SE(3), Reeds-Shepp and compounds of them. :func:`space_traits` reads them
once per post-processor, so the algorithms get plain flags and no rule that
depends on the space is spread through them.

A state's values are read and written directly (``state[i]``, ``getX()`` /
``getYaw()``, ``state.value``, ``rotation().x``, a compound state's
subspaces): ``space.copyToReals`` cannot return its values from Python and
``copyFromReals`` crashes the interpreter (``OMPL-NOTES.md``).

>>> from ompl import base as ob
>>> traits = space_traits(ob.SpaceInformation(ob.DubinsStateSpace(1.0)))
>>> traits.symmetric_distance, traits.symmetric_interpolate, traits.metric
(False, False, False)
>>> traits.values is not None
True
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from ompl import base as ob

from ..errors import StateSpaceError

__all__ = ["SpaceTraits", "space_traits", "space_name", "angle_slots", "state_reader", "state_writer", "state_key",
           "require", "rows_valid", "states_valid", "VectorArithmetic", "vector_arithmetic"]

StateReader = Callable[[ob.State], tuple]
StateWriter = Callable[[ob.State, Sequence[float]], None]


@dataclass(frozen=True)
class SpaceTraits:
    """What one ``si``'s state space promises, and how to read its states.

    ``values(state)`` gives a state's values as a tuple of floats (None for a
    space with a part this module cannot read: a discrete or time space, a
    user's own); ``dimension`` is how many values it gives.
    """

    name: str
    symmetric_distance: bool
    symmetric_interpolate: bool
    metric: bool
    values: StateReader | None
    dimension: int

    @property
    def symmetric(self) -> bool:
        """Distance and interpolation both the same either way: a motion ``b -> a`` is ``a -> b`` backwards."""
        return self.symmetric_distance and self.symmetric_interpolate


def space_name(space: ob.StateSpace) -> str:
    """``space.getName()``, or the class name where OMPL 2.0.1's binding cannot convert it.

    ``getName()`` raises ``TypeError`` on ``ProjectedStateSpace``,
    ``AtlasStateSpace`` and ``TangentBundleStateSpace`` (the wrapper spaces of
    OMPL's constrained planning): every message that names a space goes
    through here.
    """
    try:
        return str(space.getName())
    except TypeError:
        return type(space).__name__


def _leaf_reader(space: ob.StateSpace) -> tuple[StateReader, int] | None:
    if isinstance(space, ob.SE2StateSpace):        # Dubins and Reeds-Shepp spaces are SE(2) spaces
        return (lambda s: (s.getX(), s.getY(), s.getYaw())), 3
    if isinstance(space, ob.SE3StateSpace):
        def se3(s):
            r = s.rotation()
            return (s.getX(), s.getY(), s.getZ(), r.x, r.y, r.z, r.w)
        return se3, 7
    if isinstance(space, ob.RealVectorStateSpace):
        dim = space.getDimension()
        if dim == 2:
            return (lambda s: (s[0], s[1])), 2
        if dim == 3:
            return (lambda s: (s[0], s[1], s[2])), 3
        return (lambda s: tuple(s[0:dim])), dim
    if isinstance(space, ob.SO2StateSpace):
        return (lambda s: (s.value,)), 1
    if isinstance(space, ob.SO3StateSpace):
        return (lambda s: (s.x, s.y, s.z, s.w)), 4
    return None


def _reader(space: ob.StateSpace) -> tuple[StateReader, int] | None:
    leaf = _leaf_reader(space)
    if leaf is not None:
        return leaf
    if isinstance(space, ob.CompoundStateSpace):
        found = [_reader(space.getSubspace(i)) for i in range(space.getSubspaceCount())]
        parts = [p for p in found if p is not None]
        if not parts or len(parts) < len(found):
            return None
        readers = [p[0] for p in parts]
        dim = sum(p[1] for p in parts)
        if all(isinstance(space.getSubspace(i), ob.SO2StateSpace) for i in range(len(parts))):
            count = len(parts)
            return (lambda s: tuple(s[i].value for i in range(count))), dim      # a chain of angles
        return (lambda s: tuple(v for i, read in enumerate(readers) for v in read(s[i]))), dim
    return None


def state_reader(space: ob.StateSpace) -> StateReader | None:
    """``read(state) -> tuple of floats`` for states of ``space``, or None where a part cannot be read.

    R^n: the coordinates; SE(2), Dubins, Reeds-Shepp: ``(x, y, yaw)``; SE(3):
    ``(x, y, z, qx, qy, qz, qw)``; SO(2): ``(angle,)``; a compound space: its
    subspaces' values in order.
    """
    found = _reader(space)
    return None if found is None else found[0]


def angle_slots(space: ob.StateSpace) -> list[int]:
    """Where :func:`state_reader`'s values are SO(2) angles (SE(2)'s yaw, a compound's SO(2) parts); [] where none or unknown."""
    if isinstance(space, ob.SE2StateSpace):
        return [2]
    if isinstance(space, ob.SO2StateSpace):
        return [0]
    found = _reader(space)
    if found is None or not isinstance(space, ob.CompoundStateSpace):
        return []
    slots, start = [], 0
    for i in range(space.getSubspaceCount()):
        sub = space.getSubspace(i)
        slots += [start + k for k in angle_slots(sub)]
        start += _reader(sub)[1]  # type: ignore[index]   # every part has a reader: the compound has one
    return slots


def _leaf_writer(space: ob.StateSpace) -> tuple[StateWriter, int] | None:
    if isinstance(space, ob.SE2StateSpace):
        def se2(s, v):
            s.setXY(float(v[0]), float(v[1]))
            s.setYaw(float(v[2]))
        return se2, 3
    if isinstance(space, ob.SE3StateSpace):
        def se3(s, v):
            s.setXYZ(float(v[0]), float(v[1]), float(v[2]))
            r = s.rotation()
            r.x, r.y, r.z, r.w = (float(c) for c in v[3:7])
        return se3, 7
    if isinstance(space, ob.RealVectorStateSpace):
        dim = space.getDimension()

        def rn(s, v):
            for k in range(dim):
                s[k] = float(v[k])
        return rn, dim
    if isinstance(space, ob.SO2StateSpace):
        def so2(s, v):
            s.value = float(v[0])
        return so2, 1
    if isinstance(space, ob.SO3StateSpace):
        def so3(s, v):
            s.x, s.y, s.z, s.w = (float(c) for c in v[:4])
        return so3, 4
    return None


def _writer(space: ob.StateSpace) -> tuple[StateWriter, int] | None:
    leaf = _leaf_writer(space)
    if leaf is not None:
        return leaf
    if isinstance(space, ob.CompoundStateSpace):
        found = [_writer(space.getSubspace(i)) for i in range(space.getSubspaceCount())]
        parts = [p for p in found if p is not None]
        if not parts or len(parts) < len(found):
            return None
        offsets: list[int] = []
        total = 0
        for _, dim in parts:
            offsets.append(total)
            total += dim

        def compound(s, v):
            for i, ((write, dim), start) in enumerate(zip(parts, offsets)):
                write(s[i], v[start:start + dim])
        return compound, total
    return None


def state_writer(space: ob.StateSpace) -> StateWriter:
    """``write(state, values)``: the inverse of :func:`state_reader`; StateSpaceError where it has none."""
    found = _writer(space)
    if found is None:
        raise StateSpaceError(f"ptr_ompl cannot write states of {space_name(space)} ({type(space).__name__}): "
                              "it writes R^n, SO(2), SO(3), SE(2), SE(3) (Dubins, Reeds-Shepp) and compounds of them")
    return found[0]


def space_traits(si: ob.SpaceInformation) -> SpaceTraits:
    """The :class:`SpaceTraits` of ``si``'s state space (read once; the space's own answers, nothing assumed)."""
    space = si.getStateSpace()
    found = _reader(space)
    return SpaceTraits(
        name=f"{space_name(space)} ({type(space).__name__})",
        symmetric_distance=bool(space.hasSymmetricDistance()),
        symmetric_interpolate=bool(space.hasSymmetricInterpolate()),
        metric=bool(space.isMetricSpace()),
        values=None if found is None else found[0],
        dimension=0 if found is None else found[1],
    )


def state_key(si: ob.SpaceInformation) -> StateReader | None:
    """A function giving a hashable key of a state (its exact values), or None where they cannot be read."""
    return state_reader(si.getStateSpace())


@dataclass(frozen=True)
class VectorArithmetic:
    """A plain ``RealVectorStateSpace``'s own arithmetic in Python, on tuples of floats, bit for bit.

    ``interpolate(a, b, t)``, ``distance(a, b)`` and ``segment_count(a, b)``
    compute what the space's ``interpolate``, ``distance`` and
    ``validSegmentCount`` compute (OMPL's ``RealVectorStateSpace.cpp``: ``a +
    (b - a) * t`` per coordinate; the root of the squared differences summed
    in order; ``factor * ceil(distance / longestValidSegment)``), without a
    call into OMPL or a state; ``read(state)`` gives a state's values,
    ``write(state, values)`` puts them back. Built by
    :func:`vector_arithmetic`, which checks the equality on the states at hand.
    """

    dimension: int
    interpolate: Callable[[tuple, tuple, float], tuple]
    distance: Callable[[tuple, tuple], float]
    segment_count: Callable[[tuple, tuple], int]
    read: StateReader
    write: StateWriter


def _vector_arithmetic(dim: int, longest: float, factor: int) -> VectorArithmetic:
    sqrt, ceil = math.sqrt, math.ceil
    if dim == 2:
        def interpolate(a, b, t):
            return (a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t)

        def distance(a, b):
            d0, d1 = a[0] - b[0], a[1] - b[1]
            return sqrt(d0 * d0 + d1 * d1)

        def segment_count(a, b):         # distance() inlined: the walk asks it once a motion
            d0, d1 = a[0] - b[0], a[1] - b[1]
            return factor * ceil(sqrt(d0 * d0 + d1 * d1) / longest)

        def read(s):
            return (s[0], s[1])

        def write(s, v):
            s[0] = v[0]
            s[1] = v[1]
    else:
        def interpolate(a, b, t):
            return tuple([x + (y - x) * t for x, y in zip(a, b)])

        def distance(a, b):
            total = 0.0                  # summed in order, as OMPL's loop does (no compensated sum)
            for x, y in zip(a, b):
                d = x - y
                total += d * d
            return sqrt(total)

        def read(s):
            return tuple(s[0:dim])

        def write(s, v):
            for k in range(dim):
                s[k] = v[k]

        def segment_count(a, b):
            return factor * ceil(distance(a, b) / longest)

    return VectorArithmetic(dim, interpolate, distance, segment_count, read, write)


_SAMPLE_FRACTIONS = (0.5, 0.1, 0.37, 0.9, 0.0625, 0.7071067811865476)


def vector_arithmetic(si: ob.SpaceInformation, states: Sequence[ob.State]) -> VectorArithmetic | None:
    """The :class:`VectorArithmetic` of ``si``'s space when it is a plain, set up ``RealVectorStateSpace``, else None.

    None too when the Python arithmetic differs from the space's own by one
    bit on the pairs of neighbours in ``states`` (an OMPL built with fused
    multiply-adds would round differently): then the caller goes through OMPL.
    """
    space = si.getStateSpace()
    if type(space) is not ob.RealVectorStateSpace or not si.isSetup():
        return None
    longest = float(space.getLongestValidSegmentLength())
    if not (math.isfinite(longest) and longest > 0.0):
        return None
    ops = _vector_arithmetic(int(space.getDimension()), longest, int(space.getValidSegmentCountFactor()))
    out = si.allocState()
    for k, (x, y) in enumerate(zip(states[:8], states[1:9])):
        a, b = ops.read(x), ops.read(y)
        t = _SAMPLE_FRACTIONS[k % len(_SAMPLE_FRACTIONS)]
        space.interpolate(x, y, t, out)
        if (ops.read(out) != ops.interpolate(a, b, t)
                or si.distance(x, y) != ops.distance(a, b)
                or space.validSegmentCount(x, y) != ops.segment_count(a, b)):
            return None
    return ops


def require(traits: SpaceTraits, method: str, *, symmetric_distance: bool = False,
            symmetric_interpolate: bool = False, metric: bool = False) -> None:
    """Raise :class:`StateSpaceError` naming the first property ``method`` needs that the space lacks."""
    needs = (("symmetric_distance", symmetric_distance, "a symmetric distance (hasSymmetricDistance())"),
             ("symmetric_interpolate", symmetric_interpolate, "a symmetric interpolation (hasSymmetricInterpolate())"),
             ("metric", metric, "a metric distance (isMetricSpace(): symmetric, with the triangle inequality)"))
    for attribute, needed, text in needs:
        if needed and not getattr(traits, attribute):
            raise StateSpaceError(f"{method} needs {text}, which the space {traits.name} does not offer; "
                                  "use TautDropIn or PTR there")


def states_valid(si: ob.SpaceInformation, states: Sequence[ob.State]) -> bool:
    """Whether every state passes ``si.isValid`` and every motion between neighbours ``si.checkMotion``, in order."""
    return all(si.isValid(s) for s in states) and all(si.checkMotion(a, b) for a, b in zip(states[:-1], states[1:]))


def rows_valid(si: ob.SpaceInformation, rows: Sequence[Sequence[float]],
               write: StateWriter | None = None) -> bool:
    """Whether the path through ``rows`` (state values) passes ``si``: its first state, then each motion in order.

    ``write`` puts a row into a state (default: :func:`state_writer` of ``si``'s space). The states are
    ``si``'s own (two are allocated and reused), so ``rows`` may come from another ``si`` of the same
    kind of space: the way to re-check a path at another resolution.
    """
    write = state_writer(si.getStateSpace()) if write is None else write
    a, b = si.allocState(), si.allocState()
    write(a, rows[0])
    if not si.isValid(a):
        return False
    for row in rows[1:]:
        write(b, row)
        if not si.checkMotion(a, b):
            return False
        a, b = b, a
    return True
