""":func:`simplify_solution`: one call in the place of ``ss.simplifySolution()``, with a registered post-processor."""

from __future__ import annotations

import warnings

from ompl import base as ob
from ompl import geometric as og

from ..adapters import polygon_validator_of
from ..algorithms import Stats
from ..algorithms.options import check_budgets
from ..errors import ParameterError, PathError
from .base import POST_PROCESSORS

__all__ = ["simplify_solution", "default_method"]

POLYGON_METHOD = "VertexPulling"     # the README's pick on a PolygonMap setup: exact segment tests
GENERIC_METHOD = "TautDropIn"        # on any other si: only si.isValid, OMPL's motion validator's states


def default_method(si: ob.SpaceInformation) -> str:
    """The post-processor :func:`simplify_solution` picks for ``si``: VertexPulling on a PolygonMap setup, else TautDropIn."""
    return POLYGON_METHOD if polygon_validator_of(si) is not None else GENERIC_METHOD


def simplify_solution(ss: og.SimpleSetup, *, method: str | None = None, max_time: float | None = None,
                      max_checks: int | None = None, max_calls: int | None = None) -> Stats:
    """Shorten ``ss``'s solution path in place with a ptr_ompl post-processor, as ``ss.simplifySolution()`` does with OMPL's.

    Parameters
    ----------
    ss : og.SimpleSetup
        A setup after ``solve()``; its solution path (exact or approximate) is
        changed in place, so ``ss.getSolutionPath()`` is the shortened path.
    method : str or None, keyword-only
        A name in :data:`POST_PROCESSORS`. None picks by the README's table
        (:func:`default_method`): ``"VertexPulling"`` when ``ss`` comes from a
        :class:`PolygonMap` (``PolygonMap.simple_setup()``), ``"TautDropIn"`` on
        any other ``si`` (a user's validity checker behind OMPL's discrete
        motion validator).
    max_time : float or None, keyword-only
        Seconds the method may spend (None: no limit); passed to the method.
    max_checks : int or None, keyword-only
        Motion checks the method may spend (None: no limit), for the methods
        that test motions (PTR, the midpoint methods, VertexPulling).
    max_calls : int or None, keyword-only
        Validity calls the method may spend (None: no limit), for TautDropIn,
        which calls ``si.isValid`` itself (README, "Budgets"). A budget in a
        unit the method does not count raises ParameterError; ``max_checks``
        given to a method that counts validity calls is taken as ``max_calls``
        with a DeprecationWarning (its meaning before 0.2).

    Returns
    -------
    Stats
        The post-processor's ``last_stats`` (:class:`~ptr_ompl.algorithms.Stats`):
        the method's name, seconds, length before and after, whether the path
        changed, its motion checks (``motion_checks``: its input's validation
        included; on a PolygonMap setup each exact segment test counts one),
        the ``si.isValid`` calls ptr_ompl made itself (``validity_calls``: all of
        TautDropIn's; for the methods that test motions through
        ``si.checkMotion``, the calls inside OMPL's motion validator are out of
        ptr_ompl's reach and not in it) and ``stopped`` (the budget that cut
        the run short, else ``""``). Until 0.2 it was a ``SimplifyResult``
        (now a deprecated alias of ``Stats``), whose ``validity_calls`` was None
        for the methods other than TautDropIn.

    Raises
    ------
    PathError
        ``ss`` has no solution path, or the path is invalid (the method refuses
        to shorten a colliding path); the path is left as it was.
    ParameterError
        ``method`` is not registered, a budget is out of range, or a budget is
        given to a method that takes none (``HomotopicShortestPath``); the path
        is left as it was.

    Examples
    --------
    >>> import ptr_ompl
    >>> from ompl import base as ob
    >>> from ompl import geometric as og
    >>> ss = ptr_ompl.load_map("map1").simple_setup()
    >>> simplify_solution(ss)
    Traceback (most recent call last):
        ...
    ptr_ompl.errors.PathError: the setup has no solution path: call ss.solve() first (it found none, or was not run)
    """
    if not isinstance(ss, og.SimpleSetup):
        raise ParameterError(f"ss must be an og.SimpleSetup, not {type(ss).__name__}")
    max_checks, max_time = check_budgets(max_checks, max_time)
    max_calls, _ = check_budgets(max_calls, None, "max_calls")
    si = ss.getSpaceInformation()
    name = default_method(si) if method is None else method
    cls = POST_PROCESSORS.get(name) if isinstance(name, str) else None
    if cls is None:
        raise ParameterError(f"method {method!r} is not a registered post-processor; "
                             f"choose one of {sorted(POST_PROCESSORS)} or None")
    budgets = {key: value for key, value in (("max_checks", max_checks), ("max_calls", max_calls),
                                              ("max_time", max_time)) if value is not None}
    if "max_checks" in budgets and "max_checks" not in cls.budgets and "max_calls" in cls.budgets:
        warnings.warn(f"simplify_solution(max_checks=...) with {name}: {name} counts validity calls, give them as "
                      "max_calls", DeprecationWarning, stacklevel=2)
        if "max_calls" in budgets:
            raise ParameterError("give max_calls only (max_checks is its deprecated name for this method)")
        budgets["max_calls"] = budgets.pop("max_checks")
    refused = sorted(set(budgets) - set(cls.budgets))
    if refused:
        takes = " and ".join(cls.budgets) if cls.budgets else "no budget: it computes its path in one go"
        raise ParameterError(f"method {name!r} takes {takes} ({', '.join(refused)} given)")
    if not ss.haveSolutionPath():
        raise PathError("the setup has no solution path: call ss.solve() first (it found none, or was not run)")
    processor = cls(si, **budgets)  # type: ignore[arg-type]  # only the budgets, checked above
    processor.shorten(ss.getSolutionPath())     # the setup's own path, changed in place
    return processor.last_stats


from ..deprecation import moved_names as _moved_names  # noqa: E402

__getattr__ = _moved_names(__name__, {
    "SimplifyResult": ("ptr_ompl.Stats (simplify_solution returns the post-processor's last_stats)", lambda: Stats),
})
