"""The shortcutters of two Python motion-planning libraries, run on an OMPL path through the run's own checker.

An arm user who already has a Python planning library asks why not use its
shortcutter. To answer on the same paths and the same counted checker as
ptr_ompl's post-processors and OMPL's simplifiers, each peer runs on an
``og.PathGeometric`` of a ``RealVectorStateSpace`` (the libraries know joint
vectors only), asks ``si.isValid`` (so the ``CountingValidityChecker`` behind
``si`` counts its calls) for every state it would test, under its library's
default settings with its edge resolution set to the run's (OMPL's longest
valid segment: ``si.getStateValidityCheckingResolution() *
si.getMaximumExtent()``), and writes what its library returned into the path,
so that the path can be re-checked as any other result. Nothing here checks
the result: that is the caller's re-check, and the point.

* ``"pyroboplan"``: ``pyroboplan.planning.path_shortcutting.shortcut_path``
  (pyroboplan 1.3.1) with its defaults ``max_iters=100`` and ``max_step_size``
  the run's. It wants pinocchio models, which it only hands to
  ``check_collisions_along_path``; that function is replaced, during the call,
  by one that tests the same states in the same order through ``si.isValid``
  and stops at the first collision, as pyroboplan's does, so no model is built.
  It changes the list it is given (it gets a copy). Known: after a shortcut
  from ``q_low`` to ``q_high`` it keeps an edge from the waypoint before
  ``q_low`` to ``q_high`` that it never tested.
* ``"pybullet_planning"``: ``pybullet_planning.motion_planners.smoothing.smooth_path``
  (the ``pybullet-planning`` package) with its defaults
  (``max_smooth_iterations=50``, cost = the number of extend states, no
  sweep test, coarse waypoints), ``collision_fn`` asking ``si.isValid``, and
  ``extend_fn`` its ``get_extend_fn`` rule (``ceil(|q2 - q1| / resolution)``
  steps, the states after ``q1`` up to ``q2``) with the run's resolution for
  every joint.

Both draw from NumPy's and Python's global random generators: ``seed``
seeds them for the call and puts their states back afterwards. Needs the
``peers`` extra (``pip install 'ptr-ompl[peers]'``); without it,
:class:`~ptr_ompl.errors.ParameterError` says so in one line.
"""

from __future__ import annotations

import contextlib
import math
import random
import time
from collections.abc import Callable, Iterator

import numpy as np

from ompl import base as ob
from ompl import geometric as og

from ..adapters import path_from_array, path_to_array
from ..algorithms.stats import Stats
from ..errors import ParameterError, PathError, StateSpaceError

__all__ = ["PEERS", "Peer", "PyroboplanShortcut", "PybulletPlanningSmooth", "make_peer", "check_installed",
           "PEERS_EXTRA"]

PEERS_EXTRA = "pip install 'ptr-ompl[peers]'"


def _import(module: str, package: str):
    import importlib
    import warnings

    try:
        with warnings.catch_warnings():     # pybullet_planning imports scipy.spatial.kdtree, deprecated in SciPy
            warnings.simplefilter("ignore", DeprecationWarning)
            return importlib.import_module(module)
    except ImportError as exc:
        raise ParameterError(f"the peer {package} is not installed ({exc.name or module}): {PEERS_EXTRA}") from None


@contextlib.contextmanager
def _seeded(seed: int | None) -> Iterator[None]:
    """NumPy's and Python's global generators seeded with ``seed`` (None: left alone), restored afterwards."""
    if seed is None:
        yield
        return
    np_state, py_state = np.random.get_state(), random.getstate()
    np.random.seed(seed % 2**32)
    random.seed(seed)
    try:
        yield
    finally:
        np.random.set_state(np_state)
        random.setstate(py_state)


class Peer:
    """A peer's shortcutter on ``si``'s paths; ``shorten(path)`` changes the path in place (True if it changed).

    ``last_stats`` is a :class:`~ptr_ompl.algorithms.stats.Stats`: ``validity_calls`` the ``si.isValid``
    calls made for the peer, ``checks`` its collision tests of a list of states (pyroboplan) or of one
    state (pybullet_planning), lengths and seconds. ``function`` and :meth:`settings` say what ran.
    """

    name = ""
    function = ""
    module = ""                 # the module holding ``function``, imported when the peer is made
    package = ""                # how the error names what is missing
    #: what runs, in one line, for a results page (the resolution is the run's)
    description = ""

    def __init__(self, si: ob.SpaceInformation, *, seed: int | None = None) -> None:
        space = si.getStateSpace()
        if not isinstance(space, ob.RealVectorStateSpace):
            raise StateSpaceError(f"{self.name} works on joint vectors: a RealVectorStateSpace, not "
                                  f"{type(space).__name__}")
        self.si = si
        self.seed = seed
        self.dimension = space.getDimension()
        self.resolution = si.getStateValidityCheckingResolution() * si.getMaximumExtent()
        self.last_stats = Stats(method=self.name)
        self._module = self._load()

    @classmethod
    def _load(cls):
        return _import(cls.module, cls.package)

    def settings(self) -> dict:
        """The settings the peer runs with: its library's defaults, and the run's resolution."""
        raise NotImplementedError

    def _state_test(self, stats: Stats) -> Callable[[np.ndarray], bool]:
        """``valid(q)``: ``si.isValid`` of the joint vector ``q``, counted in ``stats.validity_calls``."""
        si, state, n = self.si, self.si.allocState(), self.dimension

        def valid(q):
            for i in range(n):
                state[i] = float(q[i])
            stats.validity_calls += 1
            return si.isValid(state)

        return valid

    def shorten(self, path: og.PathGeometric) -> bool:
        """Run the peer on ``path`` and write its result into ``path``; True when the path changed."""
        if not isinstance(path, og.PathGeometric):
            raise PathError(f"the path is a {type(path).__name__}, not an og.PathGeometric")
        rows = path_to_array(path, self.dimension)
        if not np.isfinite(rows).all():
            raise PathError("the path has a NaN or infinite value")
        stats = Stats(method=self.name, length_before=float(path.length()))
        start = time.perf_counter()
        with _seeded(self.seed):
            result = np.asarray(self._run([row.copy() for row in rows], stats), dtype=float).reshape(-1, self.dimension)
        stats.seconds = time.perf_counter() - start
        stats.changed = result.shape != rows.shape or not np.array_equal(result, rows)
        if stats.changed:
            path.assign(path_from_array(self.si, result))
        stats.length_after = float(path.length())
        stats.removed = max(0, len(rows) - len(result))
        self.last_stats = stats
        return stats.changed

    def _run(self, q_path: list[np.ndarray], stats: Stats) -> list:
        raise NotImplementedError


class PyroboplanShortcut(Peer):
    """pyroboplan's ``shortcut_path`` (see the module's docstring)."""

    name = "pyroboplan"
    function = "pyroboplan.planning.path_shortcutting.shortcut_path"
    module = "pyroboplan.planning.path_shortcutting"
    package = "pyroboplan (shortcut_path)"
    MAX_ITERS = 100                 # shortcut_path's default
    description = (f"`{function}(model, collision_model, q_path, max_iters={MAX_ITERS}, max_step_size=the run's "
                   "longest valid segment)` (pyroboplan 1.3.1's defaults otherwise); its "
                   "`check_collisions_along_path` is routed through the run's counted checker, testing its states in "
                   "its order and stopping at the first collision as its own does (no pinocchio model is built); "
                   "it is given a copy of the path")

    def settings(self) -> dict:
        return {"max_iters": self.MAX_ITERS, "max_step_size": self.resolution,
                "check_collisions_along_path": "routed through si.isValid (same states, same order, stops at the "
                                               "first collision)"}

    def _run(self, q_path, stats):
        module, valid = self._module, self._state_test(stats)

        def check_collisions_along_path(model, collision_model, q_path, *args, **kwargs):
            stats.checks += 1
            return not all(valid(q) for q in q_path)      # all() stops at the first invalid state, as pyroboplan does

        original = module.check_collisions_along_path
        module.check_collisions_along_path = check_collisions_along_path
        try:
            return module.shortcut_path(None, None, q_path, max_iters=self.MAX_ITERS, max_step_size=self.resolution)
        finally:
            module.check_collisions_along_path = original


class PybulletPlanningSmooth(Peer):
    """pybullet_planning's ``smooth_path`` (see the module's docstring)."""

    name = "pybullet_planning"
    function = "pybullet_planning.motion_planners.smoothing.smooth_path"
    module = "pybullet_planning.motion_planners.smoothing"
    package = "pybullet_planning (smooth_path)"
    description = (f"`{function}(path, extend_fn, collision_fn)` under its defaults (max_smooth_iterations=50, "
                   "distance = the number of extend states); `extend_fn` is its `get_extend_fn` rule with the run's "
                   "longest valid segment as every joint's resolution, `collision_fn` the run's counted checker")

    def settings(self) -> dict:
        return {"max_smooth_iterations": 50, "extend_fn": f"get_extend_fn's rule, resolution {self.resolution:.6g} "
                "per joint", "collision_fn": "not si.isValid(q)", "distance_fn": "its default (extend states)"}

    def _extend_fn(self):
        resolution = self.resolution

        def extend(q1, q2):
            # get_extend_fn(body, joints, resolutions): steps = ceil(|(q2 - q1) / resolutions|), then
            # get_refine_fn(num_steps=steps) yields q1 and steps + 1 states up to q2
            q1, diff = np.asarray(q1, dtype=float), np.asarray(q2, dtype=float) - np.asarray(q1, dtype=float)
            steps = int(math.ceil(np.linalg.norm(diff / resolution))) + 1
            yield tuple(q1)
            for i in range(1, steps + 1):
                yield tuple(q1 + diff * (i / steps))

        return extend

    def _run(self, q_path, stats):
        valid = self._state_test(stats)

        def collision_fn(q):
            stats.checks += 1
            return not valid(q)

        return self._module.smooth_path([tuple(q) for q in q_path], self._extend_fn(), collision_fn)


#: The peers by the name the bench gives them: ``PEERS[name](si, seed=...)``.
PEERS: dict[str, type[Peer]] = {"pyroboplan": PyroboplanShortcut, "pybullet_planning": PybulletPlanningSmooth}


def check_installed(name: str) -> None:
    """ParameterError for an unknown peer, or one whose library is not installed (one line: the extra to get)."""
    if name not in PEERS:
        raise ParameterError(f"unknown peer {name!r}; choose from {', '.join(PEERS)}")
    PEERS[name]._load()


def make_peer(name: str, si: ob.SpaceInformation, *, seed: int | None = None) -> Peer:
    """The peer ``name`` (a key of :data:`PEERS`) on ``si``; ParameterError for another name or a missing extra."""
    if name not in PEERS:
        raise ParameterError(f"unknown peer {name!r}; choose from {', '.join(PEERS)}")
    return PEERS[name](si, seed=seed)
