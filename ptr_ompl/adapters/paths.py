"""Reading and writing ``og.PathGeometric`` safely: checks of a path's states, and numpy conversion.

Pitfalls handled here (see ``OMPL-NOTES.md``): state views returned by a path
are never kept across a mutation (coordinates are copied out first), and
states that Python allocated are never freed by hand.
"""

from __future__ import annotations

import atexit
import math
import os
import re
import sys
import tempfile
import threading
from typing import cast

import numpy as np
from numpy.typing import ArrayLike, NDArray
from ompl import base as ob
from ompl import geometric as og

from ..errors import PathError
from .spaces import angle_slots, space_name, state_reader

__all__ = ["check_path_states", "read_planar_path", "path_to_array", "path_from_array", "write_states"]


def _first_state_copy(path):
    """A copy of ``path`` cut to its first state, for printing it with the path's own space.

    ``keepBefore`` finds the state by the space's distance, which an angle
    outside [-pi, pi) can make negative: more states may be left after it, so
    a reader takes the first state's lines only.
    """
    first = og.PathGeometric(path)
    first.keepBefore(first.getState(0))
    return first


def _printed_dimension(first):
    """How many values the space of ``first`` (a one-state path) prints for a state (0 when it was never set up).

    A RealVector state does not know its length (reading past it reads foreign
    memory), but a path prints its states with its own space. Only a one-state
    path is printed (:func:`_first_state_copy`), so the printing costs the same
    for 10 or 100,000 states.
    """
    return len(repr(first).split("\n", 1)[0].split())


def _check_dimension(si, first):
    space = si.getStateSpace()
    values = _printed_dimension(first)
    if values and values != space.getDimension():
        raise PathError(
            f"the path's states have {values} coordinate(s), but this post-processor's space "
            f"{space_name(space)} has dimension {space.getDimension()}: the path must come from the "
            "same SpaceInformation"
        )
    return values


def _check_value_count(si, first):
    """PathError unless the path's own space prints as many values a state as ``si``'s space does.

    The one check that runs before ``si`` touches a foreign state: a compound
    of 4 SO(2) angles given to a compound of 5 has the same state type, and
    ``si.distance`` on it reads past the state (the interpreter died, exit
    139). Spaces that were never set up print nothing and pass. ``first``:
    the path cut to its first state (:func:`_first_state_copy`).
    """
    values = _printed_dimension(first)
    if not values:
        return
    own = og.PathGeometric(si)
    own.append(si.allocState())         # its values are never read, only counted
    expected = _printed_dimension(own)
    if values != expected:
        raise PathError(
            f"the path's states have {values} value(s), but this post-processor's space "
            f"{space_name(si.getStateSpace())} has {expected}: the path must come from the same SpaceInformation"
        )


_PRINTING = threading.Lock()     # one capture of the C++ stdout at a time
_CAPTURE = None                  # the file it is captured into, opened at the first capture
_LAYOUTS: dict[int, tuple[object, list[str] | None]] = {}     # id(space) -> (space, its printed layout)
_NUMBER = re.compile(r"[-+]?(?:nan|inf|\d+\.?\d*(?:e[-+]?\d+)?)", re.IGNORECASE)


def _printed_structure(first):
    """How the space of ``first`` (the path cut to its first state: :func:`_first_state_copy`) prints that state,
    its values replaced by ``#`` (None where it cannot be read).

    A compound state does not know its own layout from Python: ``state[i]``
    past its component count reads foreign memory (the interpreter dies), and
    ``repr(path)`` prints the values only. ``path.print()`` prints each state's
    type and values with the path's own space (``Compound state [``,
    ``SO2State [0.5]``, ``RealVectorState [1 2]``, ``]``), to the C++
    stdout: it is read from file descriptor 1, redirected to a temporary file
    for the call. A one-state path is printed, so this costs the same for any
    path length (0.15-0.3 ms measured here on a loaded 2-core machine; the
    space's own layout is printed once and kept). Only compound paths pay it. What another
    thread writes to file descriptor 1 in that window lands in the capture
    (it is lost, and a line of it could spoil the comparison: a mismatch is
    read once more before the path is refused).
    """
    global _CAPTURE
    with _PRINTING:
        if _CAPTURE is None:
            _CAPTURE = tempfile.TemporaryFile()     # one file for the process: opening one costs ~0.1 ms
            atexit.register(_CAPTURE.close)
        out = _CAPTURE
        out.seek(0)
        out.truncate()
        try:
            sys.stdout.flush()
            saved = os.dup(1)
        except (OSError, ValueError):
            return None                 # no file descriptor 1 to borrow: only the value count is compared
        try:
            os.dup2(out.fileno(), 1)
            first.print()
        finally:
            os.dup2(saved, 1)
            os.close(saved)
        out.seek(0)
        text = out.read().decode("utf-8", "replace")
    # the first state's lines (more states may follow: _first_state_copy): a line that ends with "[" opens a
    # compound, "]" closes one
    lines = text.split(" states\n", 1)[-1].strip().splitlines()
    first_state, depth = [], 0
    for line in lines:
        line = line.strip()
        first_state.append(_NUMBER.sub("#", line))
        depth += 1 if line.endswith("[") else -1 if line == "]" else 0
        if depth <= 0:
            break
    return first_state


def _check_structure(si, first):
    """PathError unless the path's own space lays a state out as ``si``'s space does (a compound's components).

    The one check that runs before ``si`` touches a state of a generic
    compound space: a compound (SO(2), R^2) given to (R^2, SO(2)) has as many
    values and the same state type, and ``si.distance`` on it crashed the
    interpreter. ``first``: the path cut to its first state (:func:`_first_state_copy`).
    """
    theirs = _printed_structure(first)
    if theirs is None:
        return
    space = si.getStateSpace()
    known = _LAYOUTS.get(id(space))
    if known is not None and known[0] is space:
        ours = known[1]
    else:
        own = og.PathGeometric(si)
        own.append(si.allocState())         # its values are never read, only their layout printed
        ours = _printed_structure(own)
        if len(_LAYOUTS) >= 64:
            _LAYOUTS.clear()
        _LAYOUTS[id(space)] = (space, ours)     # the space is kept: its id is never another's
    if theirs != ours:
        theirs = _printed_structure(first)      # once more: another thread may have printed into the capture
    if theirs != ours and theirs is not None:
        raise PathError(
            f"the path's states are laid out as {' '.join(theirs)}, but this post-processor's space "
            f"{space_name(si.getStateSpace())} lays them out as {' '.join(ours or [])} (# a value): the path "
            "must come from the same SpaceInformation"
        )


def _check_type(si, state, i, reference=None):
    reference = type(si.allocState()) if reference is None else reference
    if type(state) is not reference:
        raise PathError(
            f"state {i} of the path is a {type(state).__name__}, but this post-processor's space "
            f"{space_name(si.getStateSpace())} makes {reference.__name__}: the path must come from "
            "the same SpaceInformation"
        )


def _length_mismatch(si, measured, path):
    return PathError(
        f"the path measures {path.length():g} in its own space but {measured:g} in this post-processor's "
        f"space {space_name(si.getStateSpace())}: the path must come from the same SpaceInformation"
    )


def check_path_states(si, path):
    """Raise :class:`PathError` unless every state of ``path`` belongs to ``si``'s space, is finite and its angles in [-π, π).

    A state from another kind of space (an SE(2) path given to an R^2
    post-processor, say) is detected by its type, a path of another dimension
    (R^n, or a compound of another number of angles) by how many values its own
    space prints (or, where that space was never set up, by its length
    measured both ways), a generic compound of another layout by how its own
    space prints a state (:func:`_printed_structure`), all before ``si``
    touches a state. Then each state: every value finite (read one by one:
    OMPL's SO(3) distance from a quaternion ``(inf, 0, 0, 0)`` to itself is 0,
    so ``si.distance(s, s)`` only backs this up where the values cannot be
    read), and every SO(2) angle in [-π, π) (outside it OMPL's SO(2) distance
    can come out negative and ``validSegmentCount`` wrap to about 4.29e9); a
    negative distance between two states is refused in any space. R^n values
    outside the space's bounds are not refused: the bounds are where a planner
    samples, any finite value is represented, and OMPL's own planners leave
    them (RRTConnect on a Dubins space: y = 20.415 on [0, 20],
    tests/test_dropin.py's car case, seed 3).
    """
    space = si.getStateSpace()
    reference = type(si.allocState())
    if path.getStateCount():
        first = _first_state_copy(path)         # one copy for every check that prints a state
        if isinstance(space, ob.RealVectorStateSpace):
            _check_dimension(si, first)
        else:
            _check_value_count(si, first)
            if reference is ob.CompoundState:
                _check_structure(si, first)
    read, angles = state_reader(space), angle_slots(space)
    states = path.getStates()
    if read is not None and states:
        try:
            read(states[0])
        except (TypeError, AttributeError):
            read = None             # a space whose states this reader does not know (Owen's): the distance alone
    length = 0.0
    for i, state in enumerate(states):
        _check_type(si, state, i, reference)
        if read is not None:
            values = read(state)
            if not all(map(math.isfinite, values)):
                raise _not_finite(i)
            if angles and not all(-math.pi <= values[k] < math.pi for k in angles):
                raise _angle_out_of_bounds(i, space, [values[k] for k in angles])
        if not math.isfinite(si.distance(state, state)):
            raise _not_finite(i)
        if i:
            step = si.distance(states[i - 1], state)
            if step < 0.0:          # never right; what an unnormalised angle does to OMPL's SO(2) distance
                raise PathError(f"the motion from state {i - 1} to state {i} of the path measures {step:g} in "
                                f"{space_name(space)}: a distance is never negative (a value outside its bounds?)")
            length += step
    if not math.isclose(length, path.length(), rel_tol=1e-9, abs_tol=1e-12):
        raise _length_mismatch(si, length, path)


def _not_finite(i):
    return PathError(f"state {i} of the path has a NaN or infinite value; a path must be finite")


def _angle_out_of_bounds(i, space, angles):
    return PathError(f"state {i} of the path has an angle outside [-pi, pi) (its SO(2) values {angles}) in "
                     f"{space_name(space)}: OMPL's SO(2) distance is wrong there (it can come out negative); "
                     "normalise the angle (math.remainder(a, 2 * math.pi), and -pi for pi)")


def read_planar_path(si, path):
    """The checks of :func:`check_path_states` for a 2-D RealVector ``si``, returning the (n, 2) coordinates.

    The fast form the post-processors use on polygon maps: the states' type is
    the same for a whole path, so one is checked; finiteness and the length
    cross-check run on the copied coordinates with numpy.
    """
    states = path.getStates()
    if not states:
        return np.zeros((0, 2))
    dimension = _check_dimension(si, _first_state_copy(path))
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


def path_from_array(si: ob.SpaceInformation, points: ArrayLike, *,
                    into: og.PathGeometric | None = None) -> og.PathGeometric:
    """A new ``og.PathGeometric`` on ``si`` through the given RealVector coordinates.

    With ``into``, that path is cleared and refilled instead: each state is
    cloned by ``into``'s own si, so the path stays on it (``path.assign``
    would move it onto ``si``).
    """
    path = og.PathGeometric(si) if into is None else into
    state = cast(ob.RealVectorStateType, si.allocState())     # typed ob.State: RealVector here
    rows = np.asarray(points, dtype=float).tolist()     # Python floats: assigning numpy scalars costs more
    if into is not None:
        into.clear()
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


def write_states(path: og.PathGeometric, new: og.PathGeometric) -> None:
    """Make ``path`` hold ``new``'s states, each cloned by ``path``'s own si: the path stays on its si.

    ``path.assign(new)`` would also move ``path`` onto ``new``'s si (OMPL's
    ``operator=`` copies the pointer): a path made on another si than the
    post-processor's would leave it silently. ``new`` must not hold views of
    ``path``'s states (they are freed first).
    """
    path.clear()
    for state in new.getStates():
        path.append(state)
