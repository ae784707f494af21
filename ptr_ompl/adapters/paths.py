"""Reading and writing ``og.PathGeometric`` safely: checks of a path's states, and numpy conversion.

Pitfalls handled here (see ``OMPL-NOTES.md``): state views returned by a path
are never kept across a mutation (coordinates are copied out first), and
states that Python allocated are never freed by hand.
"""

from __future__ import annotations

import math
from typing import cast

import numpy as np
from numpy.typing import ArrayLike, NDArray
from ompl import base as ob
from ompl import geometric as og

from ..errors import PathError

__all__ = ["check_path_states", "read_planar_path", "path_to_array", "path_from_array"]


def _printed_dimension(path):
    """How many values the path's own space prints for a state (0 when that space was never set up).

    A RealVector state does not know its length (reading past it reads foreign
    memory), but a path prints its states with its own space. Only a one-state
    copy is printed, so this costs the same for 10 or 100,000 states.
    """
    first = og.PathGeometric(path)
    first.keepBefore(first.getState(0))
    return len(repr(first).split("\n", 1)[0].split())


def _check_dimension(si, path):
    space = si.getStateSpace()
    values = _printed_dimension(path)
    if values and values != space.getDimension():
        raise PathError(
            f"the path's states have {values} coordinate(s), but this post-processor's space "
            f"{space.getName()} has dimension {space.getDimension()}: the path must come from the "
            "same SpaceInformation"
        )
    return values


def _check_value_count(si, path):
    """PathError unless the path's own space prints as many values a state as ``si``'s space does.

    The one check that runs before ``si`` touches a foreign state: a compound
    of 4 SO(2) angles given to a compound of 5 has the same state type, and
    ``si.distance`` on it reads past the state (the interpreter died, exit
    139). Spaces that were never set up print nothing and pass.
    """
    values = _printed_dimension(path)
    if not values:
        return
    own = og.PathGeometric(si)
    own.append(si.allocState())         # its values are never read, only counted
    expected = _printed_dimension(own)
    if values != expected:
        raise PathError(
            f"the path's states have {values} value(s), but this post-processor's space "
            f"{si.getStateSpace().getName()} has {expected}: the path must come from the same SpaceInformation"
        )


def _check_type(si, state, i):
    reference = type(si.allocState())
    if type(state) is not reference:
        raise PathError(
            f"state {i} of the path is a {type(state).__name__}, but this post-processor's space "
            f"{si.getStateSpace().getName()} makes {reference.__name__}: the path must come from "
            "the same SpaceInformation"
        )


def _length_mismatch(si, measured, path):
    return PathError(
        f"the path measures {path.length():g} in its own space but {measured:g} in this post-processor's "
        f"space {si.getStateSpace().getName()}: the path must come from the same SpaceInformation"
    )


def check_path_states(si, path):
    """Raise :class:`PathError` unless every state of ``path`` belongs to ``si``'s space and is finite.

    A state from another kind of space (an SE(2) path given to an R^2
    post-processor, say) is detected by its type, a path of another dimension
    (R^n, or a compound of another number of angles) by how many values its own
    space prints (or, where that space was never set up, by its length
    measured both ways); NaN and infinite values by
    ``si.distance(s, s)``, which is NaN for them in every OMPL space.
    """
    if path.getStateCount():
        if isinstance(si.getStateSpace(), ob.RealVectorStateSpace):
            _check_dimension(si, path)
        else:
            _check_value_count(si, path)
    states = path.getStates()
    length = 0.0
    for i, state in enumerate(states):
        _check_type(si, state, i)
        if not math.isfinite(si.distance(state, state)):
            raise PathError(f"state {i} of the path has a NaN or infinite value; a path must be finite")
        if i:
            length += si.distance(states[i - 1], state)
    if not math.isclose(length, path.length(), rel_tol=1e-9, abs_tol=1e-12):
        raise _length_mismatch(si, length, path)


def read_planar_path(si, path):
    """The checks of :func:`check_path_states` for a 2-D RealVector ``si``, returning the (n, 2) coordinates.

    The fast form the post-processors use on polygon maps: the states' type is
    the same for a whole path, so one is checked; finiteness and the length
    cross-check run on the copied coordinates with numpy.
    """
    states = path.getStates()
    if not states:
        return np.zeros((0, 2))
    dimension = _check_dimension(si, path)
    _check_type(si, states[0], 0)
    # One flat list of Python floats, then one array: numpy's per-row conversion costs more than
    # the OMPL reads on a 20-state path (measured ~65 -> ~35 us on map3's RRT paths).
    flat = [value for s in states for value in (s[0], s[1])]
    del states
    xy = np.array(flat, dtype=float).reshape(-1, 2)
    if not math.isfinite(sum(flat)):     # NaN or inf, or finite values whose sum overflows: look closer
        bad = np.flatnonzero(~np.isfinite(xy).all(axis=1))
        if bad.size:
            raise PathError(f"state {int(bad[0])} of the path has a NaN or infinite value; a path must be finite")
    if not dimension:
        length = float(np.hypot(*np.diff(xy, axis=0).T).sum())
        if not math.isclose(length, path.length(), rel_tol=1e-9, abs_tol=1e-12):
            raise _length_mismatch(si, length, path)
    return xy


def path_to_array(path: og.PathGeometric, dim: int | None = None) -> NDArray[np.float64]:
    """Copy a RealVector ``og.PathGeometric``'s coordinates into an ``(n, dim)`` float array.

    The copy is taken before anything can free the states, so it is safe to
    keep after the path changes.
    """
    states = cast(list[ob.RealVectorStateType], path.getStates())     # typed ob.State: RealVector here
    if dim is None:
        dim = 2
    return np.array([[s[k] for k in range(dim)] for s in states], dtype=float).reshape(len(states), dim)


def path_from_array(si: ob.SpaceInformation, points: ArrayLike) -> og.PathGeometric:
    """A new ``og.PathGeometric`` on ``si`` through the given RealVector coordinates."""
    path = og.PathGeometric(si)
    state = cast(ob.RealVectorStateType, si.allocState())     # typed ob.State: RealVector here
    rows = np.asarray(points, dtype=float).tolist()     # Python floats: assigning numpy scalars costs more
    if rows and len(rows[0]) == 2:
        for x, y in rows:
            state[0] = x
            state[1] = y
            path.append(state)        # append clones the state
        return path
    for row in rows:
        for k, value in enumerate(row):
            state[k] = value
        path.append(state)
    return path
