"""One benchmark trial, and running many of them on any ``concurrent.futures.Executor``.

A trial (:class:`TrialTask`: trial ``k`` of one :class:`BenchMap` under the run's
:class:`~ptr_ompl.benchmark.options.BenchOptions`) plans once with a stock OMPL planner (``og.RRT``
unless ``--planner``; range = the map's step or the robot scene's, OMPL's other defaults) on the set-up
``--checker`` / ``--robot`` choose (:mod:`ptr_ompl.benchmark.setups`; by default the map's exact
checkers, as :meth:`~ptr_ompl.maps.polygon_map.PolygonMap.simple_setup`) until its first exact
solution, then hands every method (:mod:`ptr_ompl.benchmark.methods`) its own copy of that raw path.
What it finds is one :class:`~ptr_ompl.benchmark.records.TrialRecord`: the schema is documented there.

Reproducibility: OMPL draws every object's seed from one process-wide
sequence, and :func:`~ptr_ompl.adapters.seed_ompl` restarts that
sequence. A trial reseeds it with its own seed right before it creates its
SimpleSetup and planner, and again (with a seed derived from the trial seed
and the method name) right before each post-processor, so a trial's raw path
and every randomized simplifier's result depend only on the trial seed and the
method, never on what ran before in the process or on which methods were
selected. Trials in one process never overlap (a lock), so thread-based
executors keep this too. Serial, ``--jobs N`` and Dask runs therefore give
identical paths; only times differ.
"""

from __future__ import annotations

import hashlib
import json
import math
import threading
from concurrent.futures import as_completed
from dataclasses import dataclass
from typing import Any

from ompl import base as ob
from ompl import geometric as og

from ..adapters import seed_ompl
from ..algorithms.stats import DropInCounts
from .methods import (OMPL_METHODS, available_methods, budget_methods, budget_unit, method_seed, run_method,
                      skip_reason)
from .options import BenchOptions
from .records import MethodError, MethodSkipped, PathRecord, TrialRecord

__all__ = [
    "OMPL_METHODS",
    "BenchMap",
    "TrialTask",
    "available_methods",
    "budget_methods",
    "method_seed",
    "run_trial",
    "run_tasks",
]

_TRIAL_LOCK = threading.Lock()
_WORLD_CACHE: dict[str, Any] = {}
_WORLD_CACHE_SIZE = 8
_SCENE_CACHE: dict[tuple, Any] = {}    # (map key, --robot's words) -> RobotScene: a scene may search its query (an arm's IK)


@dataclass(frozen=True)
class BenchMap:
    """One "map" of a run as its trials receive it, picklable: the map travels as its dict.

    ``data`` is the map's :meth:`~ptr_ompl.maps.PolygonMap.to_dict` (with its pixel grid under
    ``"raster"`` for an image map), None for a robot that brings its own world (``--maps`` does not
    apply); ``key`` identifies it in a worker's cache, where the map is built once per process.
    A run's trials are (map, trial index) pairs: every trial of a map plans the same query with its
    own seed, and the records, summaries and tables are per map.
    """

    name: str
    data: dict | None
    key: str

    @classmethod
    def of(cls, name, world):
        """The map ``world`` (a PolygonMap, or None for a robot's own world) under ``name``."""
        data = world.to_dict() if world is not None else None
        if world is not None and world.raster is not None:      # the pixel grid travels with the map
            data["raster"] = world.raster.to_dict()
        return cls(name, data, hashlib.sha1(json.dumps(data, sort_keys=True).encode()).hexdigest())

    def world(self):
        """The PolygonMap (None for a robot's own world), built once per process."""
        if self.data is None:
            return None
        world = _WORLD_CACHE.get(self.key)
        if world is None:
            from ..maps import PolygonMap
            from ..maps.raster import RasterGrid

            if len(_WORLD_CACHE) >= _WORLD_CACHE_SIZE:
                _WORLD_CACHE.clear()
            data = dict(self.data)
            raster = data.pop("raster", None)
            world = _WORLD_CACHE[self.key] = PolygonMap.from_dict(data, source=self.name)
            if raster is not None:
                world.raster = RasterGrid.from_dict(raster)
        return world


@dataclass(frozen=True)
class TrialTask:
    """One trial, picklable: trial ``trial`` of ``map`` under the run's ``options`` (its resolution filled in)."""

    map: BenchMap
    trial: int
    options: BenchOptions

    @property
    def seed(self):
        """The trial's seed: the run's seed + the trial's index."""
        return self.options.seed + self.trial


def _scene(task, world):
    """The trial's robot scene (None for the point robot), built once per process for a map and a robot."""
    from .setups import make_scene

    robot = task.options.robot
    if robot is None:
        return None
    key = (task.map.key, robot)
    scene = _SCENE_CACHE.get(key)
    if scene is None:
        if len(_SCENE_CACHE) >= _WORLD_CACHE_SIZE:
            _SCENE_CACHE.clear()
        scene = _SCENE_CACHE[key] = make_scene(world, robot)
    return scene


class _RawPath:
    """What every method of one solved trial starts from: the set-up, the raw path and the parameters of OMPL's
    methods (the planner's range ``step``, ``ropeShortcutPath``'s ``rope_delta``)."""

    def __init__(self, setup, raw, seed, step, rope_delta, simplify_time):
        self.setup, self.raw, self.seed = setup, raw, seed
        self.step, self.rope_delta, self.simplify_time = step, rope_delta, simplify_time

    def measure(self, name, budget=None):
        """Method ``name`` (with ``budget``'s keywords) on its own copy of the raw path: its outcome, and the
        points to draw of its result (None when it made none)."""
        try:
            why = skip_reason(self.setup, name)
            if why:
                return MethodSkipped(why), None
            return self._measure(name, budget)
        except Exception as exc:  # noqa: BLE001 - one broken method must not stop a sweep; it is reported
            return MethodError(f"{type(exc).__name__}: {exc}"), None

    def _measure(self, name, budget):
        setup = self.setup
        seed_ompl(method_seed(self.seed, name))
        path = og.PathGeometric(self.raw)            # the copy constructor clones every state
        calls_before, checks_before = setup.counts()
        seconds_before = setup.checker.seconds
        elapsed, stats = run_method(setup, path, name, step=self.step, rope_delta=self.rope_delta,
                                    simplify_time=self.simplify_time, budget=budget)
        checker_seconds = setup.checker.seconds - seconds_before
        calls_after, checks_after = setup.counts()
        if checks_before is not None:
            checks = checks_after - checks_before
            if stats is not None and setup.mode == "exact":
                # On a polygon map ptr_ompl's post-processors test segments in vectorized
                # batches, past the validator: their own counters hold those tests.
                checks += stats.motion_checks
        else:
            # OMPL's discrete validator keeps its count; ptr_ompl's post-processors count their own calls
            checks = stats.motion_checks if stats is not None else None
        rows = setup.to_array(path)
        record = _path_record(setup, path, rows, 1000.0 * elapsed, 1000.0 * checker_seconds, checks,
                              calls_after - calls_before)
        if stats is not None:
            record.input_checks = int(stats.input_checks)
            record.cache_hits = int(stats.extras.cache_hits) if isinstance(stats.extras, DropInCounts) else None
            record.budget_stopped = bool(stats.stopped)     # a max_checks / max_calls / max_time budget cut the run
        return record, setup.xy(rows)

    def budget_sweep(self, methods, budgets):
        """``{method: {budget: outcome}}`` for every method taking a count budget, in its own unit ("none":
        unlimited)."""
        from ..postprocessors import POST_PROCESSORS

        sweep = {}
        for name in budget_methods(methods, POST_PROCESSORS):
            unit = budget_unit(POST_PROCESSORS[name])
            sweep[name] = {"none" if budget is None else str(budget): self.measure(name, {unit: budget})[0]
                           for budget in budgets}
        return sweep


def _path_record(setup, path, rows, time_ms, checker_ms, motion_checks, validity_calls):
    """The bench's own measurements of ``path`` (its ``rows``), not what the method reports of itself."""
    exact = setup.valid_exact(rows)
    return PathRecord(length=float(path.length()), time_ms=time_ms, checker_ms=checker_ms,
                      states=int(path.getStateCount()), motion_checks=motion_checks,
                      validity_calls=int(validity_calls), valid_exact=exact, valid_own=setup.valid_own(path),
                      collides_10x=setup.collides_10x(rows))


def run_trial(task):
    """Run one trial; its :class:`~ptr_ompl.benchmark.records.TrialRecord` (with ``paths`` when the options
    keep them).

    An approximate solution (or none) within the time limit makes the trial a failure: ``solved`` is
    False and no post-processor runs. A post-processor that raises is recorded with its error message
    (a :class:`~ptr_ompl.benchmark.records.MethodError`) instead of stopping the benchmark.
    """
    with _TRIAL_LOCK:
        return _run_trial(task)


def _taut_string_length(world, xy):
    from ..algorithms import homotopic_shortest_path_length

    try:
        return float(homotopic_shortest_path_length(world, xy))
    except Exception:  # noqa: BLE001 - a robot's centre path may clip a corner its footprint check sampled past
        return math.nan


def _run_trial(task):
    from ompl import util as ou

    from .setups import BenchSetup, lengths_in_map, make_planner, planner_range, solve

    options = task.options
    ou.setLogLevel(ou.LogLevel.LOG_WARN)
    world = task.map.world()
    scene = _scene(task, world)
    seed_ompl(task.seed)
    setup = BenchSetup(world, options.checker, options.resolution, scene)
    ss, si = setup.ss, setup.si
    step = planner_range(scene, world)
    planner = make_planner(options.planner, si, step)
    ss.setPlanner(planner)
    ss.setup()
    calls_before, checks_before = setup.counts()
    seconds_before = setup.checker.seconds
    status = solve(ss, options.time_limit)
    calls_after, checks_after = setup.counts()
    planner_checker_ms = 1000.0 * (setup.checker.seconds - seconds_before)
    graph = ob.PlannerData(si)
    planner.getPlannerData(graph)
    raw = ss.getSolutionPath() if ss.haveSolutionPath() else None
    checks = checks_after - checks_before if checks_before is not None else None
    time_ms = 1000.0 * float(ss.getLastPlanComputationTime())
    if raw is not None:
        raw_rows = setup.to_array(raw)
        raw_xy = setup.xy(raw_rows).copy()
        raw_record = _path_record(setup, raw, raw_rows, time_ms, planner_checker_ms, checks, calls_after - calls_before)
    else:
        raw_rows = raw_xy = None
        raw_record = PathRecord(length=math.nan, time_ms=time_ms, checker_ms=planner_checker_ms, states=0,
                                motion_checks=checks, validity_calls=int(calls_after - calls_before),
                                valid_exact=False, valid_own=False, collides_10x=None)
    record = TrialRecord(
        trial=task.trial, seed=task.seed, status=int(status.getStatus().value),
        solved=bool(ss.haveExactSolutionPath()),
        approximate=bool(ss.haveSolutionPath() and not ss.haveExactSolutionPath()),
        graph_states=int(graph.numVertices()), raw=raw_record,
        # a fingerprint of the raw path's exact coordinates: two runs of the benchmark made the
        # same paths iff their fingerprints agree (the JSON keeps no waypoints)
        raw_path_sha1=hashlib.sha1(raw_rows.tobytes()).hexdigest() if raw_rows is not None else None,
        homotopic_length=math.nan)
    paths = {"raw": raw_xy.tolist() if raw_xy is not None else None}
    if record.solved:
        # the taut string and the optimum bound a path's length only where it is a length in the map
        in_map = lengths_in_map(world, scene)
        if in_map:
            record.homotopic_length = _taut_string_length(world, raw_xy)
        trial = _RawPath(setup, raw, task.seed, step, options.rope_delta_for(world, in_map), options.simplify_time)
        for name in options.methods:
            record.methods[name], xy = trial.measure(name)
            paths[name] = xy.tolist() if xy is not None else None
        if options.budget:
            record.budget = trial.budget_sweep(options.methods, options.budget)
    if options.keep_paths:
        record.paths = paths
    return record


def run_tasks(tasks, *, executor=None, progress=False):
    """Run every task, on ``executor`` (any ``concurrent.futures.Executor``) or inline; records in task order.

    ``progress`` shows a tqdm bar, which stays quiet when stdout is not a terminal.
    """
    import sys

    tasks = list(tasks)
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(tasks), unit="trial", disable=not sys.stdout.isatty())
    results = [None] * len(tasks)
    try:
        if executor is None:
            for k, task in enumerate(tasks):
                results[k] = run_trial(task)
                if bar is not None:
                    bar.update(1)
        else:
            futures = {executor.submit(run_trial, task): k for k, task in enumerate(tasks)}
            for future in as_completed(futures):
                results[futures[future]] = future.result()
                if bar is not None:
                    bar.update(1)
    finally:
        if bar is not None:
            bar.close()
    return results
