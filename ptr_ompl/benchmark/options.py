"""The options of a benchmark run, checked once: :class:`BenchOptions`.

``ptr-ompl bench``'s flags and :func:`~ptr_ompl.benchmark.run_benchmark`'s keywords
build one :class:`BenchOptions`; it is checked when it is made (a bad value raises
:class:`~ptr_ompl.errors.ParameterError` naming it) and travels unchanged with every
trial (:class:`~ptr_ompl.benchmark.trials.TrialTask`).

>>> options = BenchOptions(trials=3, methods=["simplifyMax", "PTR"], budget=[None, 300, 100])
>>> options.methods, options.budget, options.checker, options.planner
(('PTR', 'simplifyMax'), (100, 300, None), 'exact', 'RRT')
>>> BenchOptions(trials=0)
Traceback (most recent call last):
    ...
ptr_ompl.errors.ParameterError: trials 0 must be an integer >= 1
"""

from __future__ import annotations

import math
import numbers
import os
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from .methods import available_methods, check_methods
from .setups import check_checker, check_planner, check_resolution, check_robot
from ..errors import ParameterError

__all__ = ["BenchOptions", "DEFAULT_TRIALS", "DEFAULT_SEED", "DEFAULT_JOBS", "DEFAULT_CLI_JOBS", "DEFAULT_TIME_LIMIT",
           "DEFAULT_ROPE_DELTA_PER_STEP", "DEFAULT_SIMPLIFY_TIME", "DEFAULT_BUDGETS"]

DEFAULT_TRIALS = 100
DEFAULT_SEED = 0
DEFAULT_JOBS = 1
# The command line uses two worker processes: the default run then takes ~1.5 min on a 2-core
# machine instead of ~2.5 under load; the targets are per-trial ratios measured inside one
# process, so they do not care.
DEFAULT_CLI_JOBS = min(2, os.cpu_count() or 1)
DEFAULT_TIME_LIMIT = 10.0        # s per RRT run; generous: a failure means no exact path, not "slow"
# ropeShortcutPath's delta as a fraction of the map's step. Its cost grows roughly with
# (path length / delta)^2. `ptr-ompl bench --maps map1 --trials 3 --jobs 1 --methods
# ropeShortcutPath --rope-delta D` (seed 0) measured, for D = 5 / 15 / 30 px: 3.3 s / 0.33 s /
# 0.063 s per path (339x / 33x / 6.6x RRT's planning time) for 1448.8 / 1460.8 / 1486.0 px
# against a taut string of 1443.7 px. 5 px would make map1 alone take ~5 min.
DEFAULT_ROPE_DELTA_PER_STEP = 0.5
# simplify(path, maxTime)'s budget: about PTR's own time per path. OMPL always finishes one
# round (atLeastOnce), so this measures one round of simplify; with >= ~5 ms it converges
# like simplifyMax on these maps.
DEFAULT_SIMPLIFY_TIME = 0.001
# --budget's max_checks values (None: unlimited): from under one motion check per raw waypoint to where
# every budgeted method was within 0.1% of its unlimited mean length on map1, map3 and the maze with
# --checker discrete (docs/results.md, Budgets).
DEFAULT_BUDGETS = (30, 100, 300, 1000, 3000, None)


def _count(value, what, minimum):
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < minimum:
        raise ParameterError(f"{what} {value!r} must be an integer >= {minimum}")
    return int(value)


def _seconds(value, what, *, allow_zero=False):
    ok = isinstance(value, numbers.Real) and not isinstance(value, bool) and math.isfinite(value)
    if not ok or value < 0 or (value == 0 and not allow_zero):
        rule = ">= 0" if allow_zero else "> 0"
        raise ParameterError(f"{what} {value!r} must be a finite number of seconds {rule}")
    return float(value)


def _rope_delta(rope_delta):
    """``rope_delta`` checked; None (the map's default) where none is given."""
    if rope_delta is None:
        return None
    ok = isinstance(rope_delta, numbers.Real) and not isinstance(rope_delta, bool) and math.isfinite(rope_delta)
    if not ok or rope_delta <= 0:
        raise ParameterError(f"rope_delta {rope_delta!r} must be a finite length > 0 (map units)")
    return float(rope_delta)


def _budgets(budget):
    """The sweep's count-budget values as a tuple, ascending, None (unlimited) last; empty for no sweep.

    Its own result maps to itself, so a :class:`BenchOptions` made again from its fields is the same.
    """
    if budget is None or budget is False:
        return ()
    if budget is True:
        return DEFAULT_BUDGETS
    values = [None if value is None else _count(value, "budget", 1) for value in budget]
    return tuple(sorted({v for v in values if v is not None})) + ((None,) if None in values else ())


@dataclass(frozen=True)
class BenchOptions:
    """Every option of a benchmark run, checked and normalized when it is made.

    Made, every field holds its normalized value (``methods``, ``robot`` and ``budget`` tuples, ``checker``
    and ``planner`` names), and making it again from those values (``dataclasses.replace``) gives the same
    options. A trial reads what it needs from the one instance its task carries.

    Parameters
    ----------
    trials : int
        Trials per map (default 100); trial ``k`` has seed ``seed + k``.
    seed : int
        First trial's seed (default 0).
    methods : sequence of str, optional
        Post-processors to run (default: all of :func:`~ptr_ompl.benchmark.methods.available_methods`);
        kept as a tuple in that order.
    jobs : int
        Worker processes (default 1: inline). Ignored when ``run_benchmark`` is given an ``executor``
        or ``dask``. The workers are spawned, so a script calling this with ``jobs > 1`` needs the
        usual ``if __name__ == "__main__":`` guard.
    dask : str or None
        Address of a Dask scheduler to run the trials on (needs ``distributed``).
    time_limit : float
        Seconds the planner may run per trial (default 10); no exact path by then is a failure.
    rope_delta : float or None
        ``ropeShortcutPath``'s delta in map units (None: half the map's step where lengths are map
        lengths, else OMPL's default).
    simplify_time : float
        ``simplify(path, maxTime)``'s budget in seconds (default 0.001).
    keep_paths : bool
        Keep every trial's waypoints in its record's ``paths`` (for figures).
    checker : {"exact", "si", "discrete", "raster"} or None
        The checkers every trial plans and post-processes with (default ``exact``; see
        :mod:`ptr_ompl.benchmark.setups`); a ``robot`` implies ``discrete``. ``raster`` needs
        image maps: their pixel grid, one lookup per state, behind OMPL's discrete validator.
    resolution : float or None
        OMPL's validity-checking resolution for ``discrete`` and ``raster`` (None: the robot scene's
        own where it recommends one, the Panda's 0.005, else 0.01, OMPL's own; ``run_benchmark`` fills
        it in before the trials run).
    robot : str, sequence of str, (float, float) or None
        ``--robot``'s words: ``"box 20 10"`` (``(20, 10)`` is short for it), ``"car dubins 20"``, ... (the
        kinds of :data:`ptr_ompl.robots.ROBOT_KINDS`): plan in the scene's space, states checked exactly
        by the scene, motions by OMPL's discrete validator. Kept as a tuple of words.
    planner : str or None
        An ``ompl.geometric`` planner name (default ``RRT``); range = the map's step where it has one.
    budget : sequence of int (or None: unlimited), True, or None
        The count-budget values to sweep for the post-processors that take one (``max_checks``;
        TautDropIn's ``max_calls``); True: :data:`DEFAULT_BUDGETS`; None: no sweep. Kept as a
        tuple, ascending, None (unlimited) last; empty for no sweep.
    """

    trials: int = DEFAULT_TRIALS
    seed: int = DEFAULT_SEED
    methods: Sequence[str] | None = None
    jobs: int = DEFAULT_JOBS
    dask: str | None = None
    time_limit: float = DEFAULT_TIME_LIMIT
    rope_delta: float | None = None
    simplify_time: float = DEFAULT_SIMPLIFY_TIME
    keep_paths: bool = False
    checker: str | None = None
    resolution: float | None = None
    robot: str | Sequence[Any] | None = None
    planner: str | None = None
    budget: bool | Sequence[int | None] | None = ()

    def __post_init__(self) -> None:
        from ..adapters import MAX_SEED

        # checked in the order run_benchmark checked them before there were options (the first bad value
        # is the one reported; rope_delta and resolution, checked after the scenes were built then, now
        # come before them); each field then holds its normalized value, set the way a frozen dataclass
        # sets its own fields
        checked: dict[str, Any] = {"trials": _count(self.trials, "trials", 1), "seed": _count(self.seed, "seed", 0)}
        if checked["seed"] + checked["trials"] - 1 > MAX_SEED:
            raise ParameterError(f"seed {checked['seed']} + {checked['trials']} trials exceeds the largest seed "
                                 f"{MAX_SEED}")
        checked["jobs"] = _count(self.jobs, "jobs", 1)
        checked["time_limit"] = _seconds(self.time_limit, "time_limit")
        checked["simplify_time"] = _seconds(self.simplify_time, "simplify_time", allow_zero=True)
        checked["methods"] = check_methods(self.methods, available_methods())
        checked["robot"] = check_robot(self.robot)
        checked["checker"] = check_checker(self.checker, checked["robot"])
        checked["planner"] = check_planner(self.planner)
        checked["budget"] = _budgets(self.budget)
        checked["rope_delta"] = _rope_delta(self.rope_delta)
        checked["resolution"] = None if self.resolution is None else check_resolution(self.resolution)
        checked["keep_paths"] = bool(self.keep_paths)
        for name, value in checked.items():
            object.__setattr__(self, name, value)

    @classmethod
    def from_args(cls, args):
        """The options of ``ptr-ompl bench``'s parsed arguments (``--budget`` alone: the default sweep)."""
        budget = None if args.budget is None else (True if not args.budget else [*args.budget, None])
        return cls(trials=args.trials, seed=args.seed, methods=args.methods, jobs=args.jobs, dask=args.dask,
                   time_limit=args.time_limit, rope_delta=args.rope_delta, simplify_time=args.simplify_time,
                   keep_paths=args.figures is not None, checker=args.checker, resolution=args.resolution,
                   robot=args.robot, planner=args.planner, budget=budget)

    def rope_delta_for(self, world, in_map):
        """``ropeShortcutPath``'s delta on ``world``: the one given, else half its step where ``in_map`` (lengths
        are map lengths), else None (OMPL's default)."""
        if self.rope_delta is None and in_map:
            return DEFAULT_ROPE_DELTA_PER_STEP * world.step
        return self.rope_delta
