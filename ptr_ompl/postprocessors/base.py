"""Path post-processors for ``og.PathGeometric``, in the style of ``og.PathSimplifier``.

Each post-processor is built from a ``SpaceInformation`` and has
``rewire(path) -> bool``: it changes the path in place and returns True iff
it changed it. It refuses (with :class:`~ptr_ompl.errors.PathError`) a path
it cannot process honestly: fewer than two states, NaN values, states from
another space, or a path that already collides (shortening it would hide the
collision).
"""

from __future__ import annotations

import time

import numpy as np

from ompl import base as ob
from ompl import geometric as og

from ..adapters import (SpaceTraits, check_path_states, path_from_array, polygon_validator_of, read_planar_path,
                        space_traits)
from ..algorithms import Stats
from ..errors import PathError, StateSpaceError
from ..maps import PolygonMap, check_clearance

__all__ = ["PathPostProcessor", "POST_PROCESSORS", "register_post_processor"]


class _PathContext:
    """What a post-processor knows about ``si``: what its space offers, the polygon map behind it, if any."""

    def __init__(self, si, clearance):
        if not isinstance(si, ob.SpaceInformation):
            raise StateSpaceError(f"si must be an ompl.base.SpaceInformation, not {type(si).__name__} "
                                  "(from a SimpleSetup, pass ss.getSpaceInformation())")
        self.si = si
        self.traits = space_traits(si)          # the space's promises, read once
        self.clearance = check_clearance(clearance)
        validator = polygon_validator_of(si)
        self.world = None
        self.validator_clearance = 0.0
        if validator is not None:
            self.world = validator.world
            self.validator_clearance = validator.min_clearance
        elif self.clearance > 0.0:
            raise StateSpaceError(
                f"clearance {self.clearance:g} is honoured exactly only when si comes from a PolygonMap "
                "(PolygonMap.simple_setup); for another space, put the clearance in its validity checker"
            )

    @property
    def segment_clearance(self):
        return max(self.clearance, self.validator_clearance)


def _read_path(ctx, path):
    """Check that ``path`` holds finite states of ``ctx.si``; its (n, 2) coordinates on a polygon map, else None."""
    if ctx.world is not None:
        return read_planar_path(ctx.si, path)
    check_path_states(ctx.si, path)
    return None


def _check_input(ctx, path, xy, stats):
    """Raise PathError unless ``path`` (read as ``xy`` on a polygon map) is a valid path."""
    n = path.getStateCount()
    if xy is not None:
        world, eps = ctx.world, ctx.validator_clearance
        stats.input_checks += n - 1
        # Covered segments imply free end points, so one predicate on the whole polyline validates
        # the path; only a colliding path pays for the per-segment test that names the culprit.
        if world.finite_polyline_free(xy, eps):
            return
        segment_ok = world.finite_segments_free(np.stack([xy[:-1], xy[1:]], axis=1), eps)
        if not segment_ok.all():
            i = int(np.flatnonzero(~segment_ok)[0])
            for k in (i, i + 1):
                if not world.is_free(xy[k], eps):
                    raise PathError(f"state {k} of the input path, {tuple(xy[k].tolist())}, is in collision; "
                                    "post-processors only shorten valid paths")
            raise PathError(f"segment {i} of the input path, {tuple(xy[i].tolist())} -> {tuple(xy[i + 1].tolist())}, "
                            "collides; post-processors only shorten valid paths (it would hide the collision)")
        return
    _check_input_states(ctx, path)
    states = path.getStates()
    for i in range(n - 1):
        stats.input_checks += 1
        if not ctx.si.checkMotion(states[i], states[i + 1]):
            raise PathError(f"motion {i} -> {i + 1} of the input path is invalid; post-processors only "
                            "shorten valid paths (it would hide the collision)")
    return None


def _check_input_states(ctx, path):
    """Raise PathError unless every state of ``path`` is valid (one ``si.isValid`` each)."""
    for i, state in enumerate(path.getStates()):
        if not ctx.si.isValid(state):
            raise PathError(f"state {i} of the input path is invalid; post-processors only shorten valid paths")


def _check_kept_input_segments(ctx, states, new_states, stats):
    """Lazy input validation: motion-check the input segments the output keeps; PathError if one collides.

    The other input segments were replaced by shortcuts that were themselves
    tested, so the output is valid whatever those segments held.
    """
    index = {id(s): i for i, s in enumerate(states)}
    for a, b in zip(new_states[:-1], new_states[1:]):
        i, j = index.get(id(a)), index.get(id(b))
        if i is not None and j == i + 1:
            stats.input_checks += 1
            if not ctx.si.checkMotion(a, b):
                raise PathError(f"motion {i} -> {j} of the input path is invalid and no shortcut replaces it; "
                                "post-processors only shorten valid paths (it would hide the collision)")


class PathPostProcessor:
    """Base of ptr_ompl's post-processors: validation, the polygon fast path, the in-place update.

    A subclass sets ``name`` and implements :meth:`_process_points` (on a
    polygon map: the path's ``(n, 2)`` coordinates in, new coordinates out)
    and :meth:`_process_states` (any space: the path's states in, a list of
    states out; it may allocate new ones with ``si.allocState()``).
    ``self.world`` is the :class:`PolygonMap` behind ``si`` (or None),
    ``self.segment_clearance`` the clearance every new segment must keep and
    ``self.traits`` what ``si``'s space offers
    (:class:`~ptr_ompl.adapters.spaces.SpaceTraits`: symmetric distance and
    interpolation, metric). A subclass that needs a property refuses a space
    without it in ``__init__`` (:func:`~ptr_ompl.adapters.spaces.require`),
    before it touches any path.

    ``lazy_input_check`` (a class attribute, default False): on the generic
    route (any ``si``), validate the input's states first and, after
    processing, only the input segments the output keeps. A subclass may set
    it when its ``_process_states`` returns the input's state objects it
    keeps as they are and tests every segment it creates.
    """

    name: str | None = None
    lazy_input_check = False
    budgets: tuple[str, ...] = ()
    """The budget keywords the class takes: ``("max_checks", "max_time")`` (motion checks), ``("max_calls",
    "max_time")`` (validity calls) or ``()`` (it computes its path in one go)."""

    def __init__(self, si: ob.SpaceInformation, *, clearance: float = 0.0, check_input: bool = True) -> None:
        self._ctx = _PathContext(si, clearance)
        self.check_input = bool(check_input)
        self.last_stats = Stats()

    @property
    def si(self) -> ob.SpaceInformation:
        return self._ctx.si

    @property
    def clearance(self) -> float:
        """The minimum clearance epsilon new segments keep."""
        return self._ctx.clearance

    @property
    def world(self) -> PolygonMap | None:
        return self._ctx.world

    @property
    def traits(self) -> SpaceTraits:
        """What ``si``'s state space offers (:class:`~ptr_ompl.adapters.spaces.SpaceTraits`)."""
        return self._ctx.traits

    @property
    def segment_clearance(self) -> float:
        return self._ctx.segment_clearance

    def rewire(self, path: og.PathGeometric) -> bool:
        """Shorten ``path`` (an ``og.PathGeometric``) in place; True iff it changed.

        A path of 2 states is returned untouched (False); 0 or 1 states, NaN
        values, foreign states or (with ``check_input``) a colliding path raise
        :class:`~ptr_ompl.errors.PathError`. ``last_stats`` says what the call did.
        """
        stats = Stats(method=self.name or type(self).__name__)
        self.last_stats = stats
        start = time.perf_counter()
        changed = self._rewire(path, stats)
        stats.seconds = time.perf_counter() - start
        stats.changed = changed
        stats.length_after = path.length()
        return changed

    def _rewire(self, path, stats):
        ctx = self._ctx
        if not isinstance(path, og.PathGeometric):
            raise PathError(f"the path is a {type(path).__name__}, not an og.PathGeometric "
                            "(getSolutionPath() returns None when the planner found no solution)")
        n = path.getStateCount()
        if n < 2:
            raise PathError(f"the path has {n} state(s); a path needs at least a start and a goal")
        xy = _read_path(ctx, path)
        stats.length_before = path.length()
        lazy = self.check_input and xy is None and self.lazy_input_check and n >= 3
        if lazy:
            _check_input_states(ctx, path)
        elif self.check_input:
            _check_input(ctx, path, xy, stats)
        if n < 3:
            return False
        if xy is not None:
            new_xy = np.asarray(self._process_points(xy, stats), dtype=float)
            if new_xy.shape == xy.shape and np.array_equal(new_xy, xy):
                return False
            path.assign(path_from_array(ctx.si, new_xy))
            return True
        states = path.getStates()
        new_states = self._process_states(states, stats)
        if lazy:
            _check_kept_input_segments(ctx, states, new_states, stats)
        if len(new_states) == len(states) and all(a is b for a, b in zip(new_states, states)):
            return False
        new_path = og.PathGeometric(ctx.si, list(new_states))     # clones before the old states go
        del states, new_states
        path.assign(new_path)
        return True

    def _process_points(self, xy, stats):
        raise NotImplementedError

    def _process_states(self, states, stats):
        raise NotImplementedError

    def _polygon_connect_many(self, xy):
        """``connect_many(pairs)`` for the batched algorithms: exact tests between rows of ``xy``."""
        world, eps = self._ctx.world, self._ctx.segment_clearance
        test = world.finite_segments_free      # xy was checked finite: skip the public checks per call

        def connect_many(pairs):
            # take() rather than xy[index]: numpy's fancy indexing costs ~4 us more a call on a few pairs
            return test(xy.take(np.array(pairs, dtype=np.intp), axis=0), eps).tolist()

        return connect_many


POST_PROCESSORS: dict[str, type[PathPostProcessor]] = {}
"""Every registered post-processor class by name (``"PTR"``, ``"VertexPulling"``, ...)."""


def register_post_processor(name: str, cls: type[PathPostProcessor]) -> type[PathPostProcessor]:
    """Add a post-processor class to :data:`POST_PROCESSORS` under ``name``."""
    if name in POST_PROCESSORS and POST_PROCESSORS[name] is not cls:
        raise ValueError(f"a post-processor named {name!r} is already registered")
    POST_PROCESSORS[name] = cls
    return cls
