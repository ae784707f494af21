"""Path post-processors for ``og.PathGeometric``, in the style of ``og.PathSimplifier``: the one template.

Each post-processor is built from a ``SpaceInformation`` and has
``shorten(path) -> bool``: it changes the path in place and returns True iff
it changed it. Every one runs the same template (:meth:`PathPostProcessor.shorten`),
through the one checking core (:class:`~ptr_ompl.adapters.core.CheckingCore`,
built from ``si`` at each call):

1. **input checks**: the path is an ``og.PathGeometric`` of at least two
   finite states of this space, and valid (states, and motions in the path's
   direction; or lazily: the states first, the motions the result keeps after);
   else :class:`~ptr_ompl.errors.PathError`, with the path untouched;
2. **the method's own work**: :meth:`~PathPostProcessor.shorten_points` on the
   exact polygon route (the path's (x, y) coordinates, batched exact tests), else
   :meth:`~PathPostProcessor.shorten_states` on any ``si``;
3. **the final gate**: every motion of the result was tested, it is no longer
   than the input, its start and goal are the input's;
4. the write back into the user's path, and ``last_stats``.
"""

from __future__ import annotations

import time
import warnings

import numpy as np
from numpy.typing import NDArray
from ompl import base as ob
from ompl import geometric as og

from ..adapters import CheckingCore, SpaceTraits, space_traits
from ..adapters.core import exact_polygon_route
from ..algorithms import Budget, Stats
from ..algorithms.options import check_budgets
from ..errors import StateSpaceError
from ..maps import PolygonMap, check_clearance

__all__ = ["PathPostProcessor", "POST_PROCESSORS", "register_post_processor"]


class PathPostProcessor:
    """Base of ptr_ompl's post-processors: the one template (module docstring) over the one checking core.

    A subclass sets ``name`` and implements the two hooks the template calls
    (callers call :meth:`shorten`): :meth:`shorten_points` (on the exact polygon
    route: the path's ``(n, 2)`` coordinates in, new coordinates out) and
    :meth:`shorten_states` (any space: the path's states in, a list of states
    out; it may allocate new ones with ``si.allocState()``); both get the call's
    :class:`~ptr_ompl.adapters.core.CheckingCore`, whose ``stats`` and
    ``budget`` they fill and spend. The hooks of 0.1, ``_process_points(xy,
    stats)`` and ``_process_states(states, stats)``, still work for one release
    (a DeprecationWarning when the subclass is defined). ``self.traits`` is what ``si``'s space
    offers (:class:`~ptr_ompl.adapters.spaces.SpaceTraits`: symmetric distance
    and interpolation, metric); a subclass that needs a property refuses a
    space without it in ``__init__``
    (:func:`~ptr_ompl.adapters.spaces.require`), before it touches any path.

    Class attributes a subclass may set:

    ``budgets``
        The budget keywords it takes: ``("max_checks", "max_time")`` (motion
        checks), ``("max_calls", "max_time")`` (validity calls) or ``()``.
    ``lazy_input_check`` (default False)
        On the generic route (any ``si``), validate the input's states first
        and, after processing, only the input motions the output keeps. For a
        method whose ``shorten_states`` returns the input's state objects it
        keeps as they are and tests every motion it creates.
    ``exact_route`` (default True)
        Take the exact polygon route when the checkers in force allow it.
    ``checks_own_input`` (default False)
        The method tests the input itself as its work goes, always (TautDropIn:
        every state, and the input motions the result keeps, spending its
        budget on them; a colliding one it needs raises ``PathError``): step 1
        then only reads the path, and tests a 2-state path (its states and its motion).
    """

    name: str | None = None
    budgets: tuple[str, ...] = ()
    lazy_input_check = False
    exact_route = True
    checks_own_input = False

    def __init__(self, si: ob.SpaceInformation, *, clearance: float = 0.0, check_input: bool = True) -> None:
        if not isinstance(si, ob.SpaceInformation):
            raise StateSpaceError(f"si must be an ompl.base.SpaceInformation, not {type(si).__name__} "
                                  "(from a SimpleSetup, pass ss.getSpaceInformation())")
        self._si = si
        self._traits = space_traits(si)          # an si's space never changes: its promises are read once
        self._clearance = check_clearance(clearance)
        if self._clearance > 0.0 and exact_polygon_route(si)[0] is None:
            raise StateSpaceError(
                f"clearance {self._clearance:g} is honoured exactly only when si comes from a PolygonMap "
                "(PolygonMap.simple_setup); for another space, put the clearance in its validity checker"
            )
        self.check_input = bool(check_input)
        self._limits: tuple[int | None, float | None] = (None, None)
        self.last_stats = Stats(method=self.name or "")

    @property
    def si(self) -> ob.SpaceInformation:
        return self._si

    @property
    def clearance(self) -> float:
        """The minimum clearance epsilon new segments keep."""
        return self._clearance

    @property
    def traits(self) -> SpaceTraits:
        """What ``si``'s state space offers (:class:`~ptr_ompl.adapters.spaces.SpaceTraits`)."""
        return self._traits

    @property
    def world(self) -> PolygonMap | None:
        """The :class:`PolygonMap` whose exact route the checkers in force offer now, else None."""
        return exact_polygon_route(self._si)[0]

    @property
    def segment_clearance(self) -> float:
        """The clearance new segments keep on the exact route: this one's or the checkers', the larger."""
        return max(self._clearance, exact_polygon_route(self._si)[1])

    @property
    def budget_unit(self) -> str | None:
        """The count this class's budget is in (``"max_checks"`` or ``"max_calls"``), None if it takes none."""
        return next((unit for unit in self.budgets if unit != "max_time"), None)

    def _set_budgets(self, count: int | None, max_time: float | None) -> tuple[int | None, float | None]:
        """Check the budget of this class's unit (``budgets``) and keep it for every call; returns it."""
        self._limits = check_budgets(count, max_time, self.budget_unit or "max_checks")
        return self._limits

    def shorten(self, path: og.PathGeometric) -> bool:
        """Shorten ``path`` (an ``og.PathGeometric``) in place; True iff it changed.

        A path of 2 states is returned untouched (False); 0 or 1 states, NaN
        values, foreign states or (with ``check_input``) a colliding path raise
        :class:`~ptr_ompl.errors.PathError`, with the path untouched.
        ``last_stats`` says what the call did.
        """
        stats = Stats(method=self.name or type(self).__name__)
        self.last_stats = stats
        start = time.perf_counter()
        core = CheckingCore(self._si, traits=self._traits, clearance=self._clearance, stats=stats,
                            budget=Budget(*self._limits, unit=self.budget_unit or "max_checks"),
                            exact_route=self.exact_route)
        changed = self._run(core, path)
        stats.seconds = time.perf_counter() - start
        stats.changed = changed
        stats.length_after = path.length()
        return changed

    def rewire(self, path: og.PathGeometric) -> bool:
        """Deprecated (0.2): the name of :meth:`shorten` in 0.1 (the paper's word; every method here shortens)."""
        warnings.warn(f"{type(self).__name__}.rewire(path) is deprecated: call shorten(path), the same call",
                      DeprecationWarning, stacklevel=2)
        return self.shorten(path)

    def _run(self, core: CheckingCore, path: og.PathGeometric) -> bool:
        """Steps 1-4 of the template (module docstring)."""
        data = core.read_input(path)
        core.stats.length_before = data.length
        lazy = self.check_input and data.xy is None and self.lazy_input_check and data.n >= 3
        if self.checks_own_input:
            if data.n < 3:
                core.validate_input(data)           # nothing to shorten, and nothing to hide either
        elif lazy:
            core.validate_states(data)
        elif self.check_input:
            core.validate_input(data)
        if data.n < 3:
            return False
        if data.xy is not None:
            return core.finish_points(path, data, self.shorten_points(core, data.xy))
        new_states = self.shorten_states(core, data.states)
        if lazy:
            core.validate_kept(data, new_states)
        return core.finish_states(path, data, new_states)

    def shorten_points(self, core: CheckingCore, xy: NDArray[np.float64]) -> NDArray[np.float64]:
        """The method's work on the exact polygon route: ``(n, 2)`` coordinates in, new coordinates out."""
        raise NotImplementedError

    def shorten_states(self, core: CheckingCore, states: list) -> list:
        """The method's work on any ``si``: the path's states in, a list of states out (the ends kept as objects)."""
        raise NotImplementedError

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        old = [hook for hook in ("_process_points", "_process_states") if hook in vars(cls)]
        if old:
            warnings.warn(f"{cls.__name__} implements {', '.join(old)}, the post-processor hooks of 0.1: implement "
                          "shorten_points(core, xy) and shorten_states(core, states) instead", DeprecationWarning,
                          stacklevel=2)
        if "_process_points" in vars(cls) and "shorten_points" not in vars(cls):
            cls.shorten_points = lambda self, core, xy: self._process_points(xy, core.stats)
        if "_process_states" in vars(cls) and "shorten_states" not in vars(cls):
            cls.shorten_states = lambda self, core, states: self._process_states(states, core.stats)


POST_PROCESSORS: dict[str, type[PathPostProcessor]] = {}
"""Every registered post-processor class by name (``"PTR"``, ``"VertexPulling"``, ...)."""


def register_post_processor(name: str, cls: type[PathPostProcessor]) -> type[PathPostProcessor]:
    """Add a post-processor class to :data:`POST_PROCESSORS` under ``name``."""
    if name in POST_PROCESSORS and POST_PROCESSORS[name] is not cls:
        raise ValueError(f"a post-processor named {name!r} is already registered")
    POST_PROCESSORS[name] = cls
    return cls

