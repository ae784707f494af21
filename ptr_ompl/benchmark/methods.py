"""The methods a trial can run on a raw path: which exist, how each kind is run, its seed and its budget.

Two kinds today: OMPL's ``PathSimplifier`` methods (:data:`OMPL_METHODS`, by OMPL's
names) and ptr_ompl's registered post-processors (:data:`ptr_ompl.POST_PROCESSORS`,
which keep a :class:`~ptr_ompl.Stats` in ``last_stats``). :func:`run_method` runs
either on a path in place; a further kind (another library's shortcutter) is one more
name list in :func:`available_methods` and one more branch in :func:`run_method`.
"""

from __future__ import annotations

import time
import zlib

from ompl import geometric as og

from ..errors import ParameterError

__all__ = ["OMPL_METHODS", "available_methods", "check_methods", "method_seed", "budget_unit", "budget_methods",
           "perturb_step", "run_method", "skip_reason"]

# OMPL's PathSimplifier methods, in the order the tables list them (OMPL's names).
OMPL_METHODS = (
    "reduceVertices",
    "collapseCloseVertices",
    "partialShortcutPath",
    "ropeShortcutPath",
    "smoothBSpline",
    "perturbPath",
    "simplify",
    "simplifyMax",
)

# ptr_ompl's post-processors that compute on the polygon map itself: not run outside --checker exact
_NEED_POLYGON_MAP = ("HomotopicShortestPath",)


def _post_processors():
    """``POST_PROCESSORS``: importing :mod:`ptr_ompl.postprocessors` has registered every one of ptr_ompl's."""
    from ..postprocessors import POST_PROCESSORS

    return POST_PROCESSORS


def available_methods():
    """Names of every post-processor a trial can run: PTR, OMPL's simplifiers, the other registered ones."""
    registered = list(_post_processors())
    others = [name for name in registered if name != "PTR" and name not in OMPL_METHODS]
    return ["PTR", *OMPL_METHODS, *others]


def check_methods(methods, known):
    """The methods to run, in ``known``'s order; raise ParameterError naming an unknown one."""
    if methods is None:
        return tuple(known)
    if isinstance(methods, str):
        methods = [methods]
    if "RRT" in methods:
        raise ParameterError("'RRT' is always run (it makes the raw path); list only post-processors")
    unknown = [m for m in methods if m not in known]
    if unknown:
        raise ParameterError(f"unknown method(s) {', '.join(map(repr, unknown))}; choose from {', '.join(known)}")
    chosen = set(methods)
    return tuple(m for m in known if m in chosen)


def method_seed(trial_seed, name):
    """The seed a post-processor gets in trial ``trial_seed``: fixed by the trial seed and the method name.

    Derived with CRC-32, so it does not depend on which other methods run.
    """
    from ..adapters import MAX_SEED

    return zlib.crc32(f"{trial_seed}/{name}".encode()) % (MAX_SEED + 1)


def budget_unit(cls):
    """The count budget a post-processor class takes (``"max_checks"`` or ``"max_calls"``), None if it takes none."""
    return next((unit for unit in cls.budgets if unit != "max_time"), None)


def budget_methods(methods, registry=None):
    """The methods among ``methods`` whose class takes a count budget (its ``budgets`` attribute)."""
    registry = _post_processors() if registry is None else registry
    return [name for name in methods if name in registry and budget_unit(registry[name]) is not None]


def perturb_step(setup, step):
    """``perturbPath``'s ``stepSize``: the planner's range ``step``, or OMPL's default range where it is None.

    OMPL 2.0.1's ``simplify`` never calls ``perturbPath`` (its disassembly calls partialShortcutPath,
    findBetterGoal, smoothBSpline, checkAndRepair, reduceVertices and collapseCloseVertices), so OMPL
    gives no step of its own; the planner's range (a fifth of the space's extent by OMPL's default)
    is the step a planner of this space takes.
    """
    if step is not None:
        return float(step)
    from .setups import OMPL_RANGE_SHARE

    return OMPL_RANGE_SHARE * setup.si.getMaximumExtent()


def skip_reason(setup, name):
    """Why ``name`` cannot run on this setup ('' when it can): HomotopicShortestPath needs a polygon map."""
    if name in _NEED_POLYGON_MAP and setup.mode != "exact":
        return f"{name} needs a polygon map (si from PolygonMap.simple_setup): not run with --checker {setup.mode}"
    return ""


def _ompl_call(name, setup, step, rope_delta, simplify_time):
    """``f(simplifier, path)`` running OMPL's method ``name`` with the benchmark's parameters."""
    if name == "ropeShortcutPath":
        if rope_delta is None:             # OMPL's default delta (1.0 in the space's distance)
            return lambda ps, path: ps.ropeShortcutPath(path)
        return lambda ps, path: ps.ropeShortcutPath(path, rope_delta)
    if name == "simplify":
        return lambda ps, path: ps.simplify(path, simplify_time)
    if name == "perturbPath":
        size = perturb_step(setup, step)
        return lambda ps, path: ps.perturbPath(path, size)
    return lambda ps, path: getattr(ps, name)(path)


def run_method(setup, path, name, *, step, rope_delta, simplify_time, budget=None):
    """Run method ``name`` on ``path`` in place; ``(seconds, its last_stats or None)``.

    ``step`` is the planner's range (None: OMPL's default), ``rope_delta`` ``ropeShortcutPath``'s delta
    (None: OMPL's default), ``simplify_time`` ``simplify``'s budget in seconds; ``budget`` the keywords of
    a post-processor's count budget (``{"max_checks": 100}``), None for none.
    """
    if name in OMPL_METHODS:
        simplifier = og.PathSimplifier(setup.si)
        call = _ompl_call(name, setup, step, rope_delta, simplify_time)
        start = time.perf_counter()
        call(simplifier, path)
        return time.perf_counter() - start, None
    processor = _post_processors()[name](setup.si, **(budget or {}))
    start = time.perf_counter()
    processor.shorten(path)
    return time.perf_counter() - start, processor.last_stats
