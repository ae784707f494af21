"""One benchmark trial, and running many of them on any ``concurrent.futures.Executor``.

A trial plans once with a stock OMPL planner (``og.RRT`` unless ``--planner``; range = the
map's step or the robot scene's, OMPL's other defaults) on the set-up ``--checker`` /
``--robot`` choose (:mod:`ptr_ompl.benchmark.setups`; by default the map's exact checkers, as
:meth:`~ptr_ompl.maps.polygon_map.PolygonMap.simple_setup`) until its first exact solution,
then hands every post-processor its own copy of that raw path and records, for each, the
length, its own time and the time spent inside the validity checker, the state count, the
motion checks it spent (None where OMPL's discrete validator keeps the count), the
state-validity calls it caused, ``TautDropIn``'s cache hits, and whether the result is valid
under the run's own checkers, under the exact check and (``discrete``) at ten times the
resolution.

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
import math
import threading
import time
import zlib
from concurrent.futures import as_completed
from dataclasses import dataclass

from ompl import base as ob
from ompl import geometric as og

from ..adapters import seed_ompl
from ..errors import ParameterError

__all__ = [
    "OMPL_METHODS",
    "TrialTask",
    "available_methods",
    "budget_methods",
    "method_seed",
    "run_trial",
    "run_tasks",
]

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

_TRIAL_LOCK = threading.Lock()
_WORLD_CACHE = {}
_WORLD_CACHE_SIZE = 8
_SCENE_CACHE = {}          # (map key, --robot's words) -> RobotScene: a scene may search its query (an arm's IK)


def _ptr_ompl_post_processors():
    """``POST_PROCESSORS``: importing :mod:`ptr_ompl.postprocessors` has registered every one of ptr_ompl's."""
    from ..postprocessors import POST_PROCESSORS

    return POST_PROCESSORS


def available_methods():
    """Names of every post-processor a trial can run: PTR, OMPL's simplifiers, the other registered ones."""
    registered = list(_ptr_ompl_post_processors())
    others = [name for name in registered if name != "PTR" and name not in OMPL_METHODS]
    return ["PTR", *OMPL_METHODS, *others]


def method_seed(trial_seed, name):
    """The seed a post-processor gets in trial ``trial_seed``: fixed by the trial seed and the method name.

    Derived with CRC-32, so it does not depend on which other methods run.
    """
    from ..adapters import MAX_SEED

    return zlib.crc32(f"{trial_seed}/{name}".encode()) % (MAX_SEED + 1)


@dataclass(frozen=True)
class TrialTask:
    """Everything one trial needs, picklable (the map travels as its dict, built once per process).

    ``map_data`` is None for a robot that brings its own world (``--maps`` does not apply);
    ``rope_delta`` is ``ropeShortcutPath``'s ``delta`` in map units (None: OMPL's default);
    ``simplify_time`` the budget in seconds given to ``simplify(path, maxTime)``;
    ``keep_paths`` returns the waypoints of the raw path and of every result;
    ``checker``, ``resolution``, ``robot`` (``--robot``'s words) and ``planner`` choose the set-up
    (:mod:`ptr_ompl.benchmark.setups`); ``budgets`` the ``max_checks`` values of
    the budget sweep (None: unlimited; empty: no sweep).
    """

    map_name: str
    map_data: dict | None
    map_key: str
    index: int
    seed: int
    methods: tuple
    time_limit: float
    rope_delta: float | None
    simplify_time: float
    keep_paths: bool = False
    checker: str = "exact"
    resolution: float = 0.01
    robot: tuple = None
    planner: str = "RRT"
    budgets: tuple = ()


def _world(task):
    if task.map_data is None:
        return None
    world = _WORLD_CACHE.get(task.map_key)
    if world is None:
        from ..maps import PolygonMap

        if len(_WORLD_CACHE) >= _WORLD_CACHE_SIZE:
            _WORLD_CACHE.clear()
        from ..maps.raster import RasterGrid

        data = dict(task.map_data)
        raster = data.pop("raster", None)
        world = _WORLD_CACHE[task.map_key] = PolygonMap.from_dict(data, source=task.map_name)
        if raster is not None:
            world.raster = RasterGrid.from_dict(raster)
    return world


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


def _scene(task, world):
    """The trial's robot scene (None for the point robot), built once per process for a map and a robot."""
    from .setups import make_scene

    if task.robot is None:
        return None
    key = (task.map_key, task.robot)
    scene = _SCENE_CACHE.get(key)
    if scene is None:
        if len(_SCENE_CACHE) >= _WORLD_CACHE_SIZE:
            _SCENE_CACHE.clear()
        scene = _SCENE_CACHE[key] = make_scene(world, task.robot)
    return scene


def _ompl_call(name, task, setup, step):
    """``f(simplifier, path)`` running OMPL's method ``name`` with the benchmark's parameters."""
    if name == "ropeShortcutPath":
        if task.rope_delta is None:             # OMPL's default delta (1.0 in the space's distance)
            return lambda ps, path: ps.ropeShortcutPath(path)
        return lambda ps, path: ps.ropeShortcutPath(path, task.rope_delta)
    if name == "simplify":
        return lambda ps, path: ps.simplify(path, task.simplify_time)
    if name == "perturbPath":
        size = perturb_step(setup, step)
        return lambda ps, path: ps.perturbPath(path, size)
    return lambda ps, path: getattr(ps, name)(path)


def _run_method(setup, path, name, task, registry, options=None, step=None):
    """Run post-processor ``name`` on ``path`` in place; ``(seconds, stats or None, processor or None)``."""
    if name in OMPL_METHODS:
        simplifier = og.PathSimplifier(setup.si)
        call = _ompl_call(name, task, setup, step)
        start = time.perf_counter()
        call(simplifier, path)
        return time.perf_counter() - start, None, None
    processor = registry[name](setup.si, **(options or {}))
    start = time.perf_counter()
    processor.rewire(path)
    return time.perf_counter() - start, processor.last_stats, processor


def _measure(setup, raw, name, task, registry, trial_seed, options=None, step=None):
    """Run post-processor ``name`` on a copy of ``raw``; its record (and its waypoints)."""
    skip = _skip_reason(setup, name, registry)
    if skip:
        return {"skipped": skip}, None
    seed_ompl(method_seed(trial_seed, name))
    path = og.PathGeometric(raw)            # the copy constructor clones every state
    calls_before, checks_before = setup.counts()
    seconds_before = setup.checker.seconds
    elapsed, stats, processor = _run_method(setup, path, name, task, registry, options, step)
    checker_seconds = setup.checker.seconds - seconds_before
    calls_after, checks_after = setup.counts()
    if checks_before is not None:
        checks = checks_after - checks_before
        if stats is not None:
            # On a polygon map ptr_ompl's post-processors test segments in vectorized
            # batches, past the validator: their own counters hold those tests.
            checks += stats.checks + stats.input_checks if setup.mode == "exact" else 0
    else:
        # OMPL's discrete validator keeps its count; ptr_ompl's post-processors count their own calls
        checks = stats.checks + stats.input_checks if stats is not None else None
    rows = setup.to_array(path)
    exact = setup.valid_exact(rows)
    extras = stats.extras if stats is not None else None
    record = {
        "length": float(path.length()),
        "time_ms": 1000.0 * elapsed,
        "checker_ms": 1000.0 * checker_seconds,
        "states": int(path.getStateCount()),
        "checks": checks,
        "motion_checks": checks,
        "validity_calls": int(calls_after - calls_before),
        "valid": exact,
        "valid_own": setup.valid_own(path),
        "valid_exact": exact,
        "collides_10x": setup.collides_10x(rows),
        "cache_hits": int(extras.cache_hits) if extras is not None else None,
    }
    if stats is not None:
        record["input_checks"] = int(stats.input_checks)
        record["budget_stopped"] = bool(stats.stopped)     # a max_checks / max_time budget cut the run
    return record, setup.xy(rows)


def _skip_reason(setup, name, registry):
    """Why ``name`` cannot run on this setup ('' when it can): HomotopicShortestPath needs a polygon map."""
    if name in OMPL_METHODS or setup.mode == "exact":
        return ""
    cls = registry[name]
    if getattr(cls, "needs_polygon_map", False) or name == "HomotopicShortestPath":
        return f"{name} needs a polygon map (si from PolygonMap.simple_setup): not run with --checker {setup.mode}"
    return ""


def run_trial(task):
    """Run one trial; a JSON-ready dict (plus ``paths`` when ``task.keep_paths``).

    An approximate solution (or none) within ``task.time_limit`` makes the
    trial a failure: ``solved`` is False and no post-processor runs. A
    post-processor that raises is recorded with its error message instead of
    stopping the benchmark.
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

    ou.setLogLevel(ou.LogLevel.LOG_WARN)
    registry = _ptr_ompl_post_processors()
    world = _world(task)
    scene = _scene(task, world)
    seed_ompl(task.seed)
    setup = BenchSetup(world, task.checker, task.resolution, scene)
    ss, si = setup.ss, setup.si
    step = planner_range(scene, world)
    planner = make_planner(task.planner, si, step)
    ss.setPlanner(planner)
    ss.setup()
    calls_before, checks_before = setup.counts()
    seconds_before = setup.checker.seconds
    status = solve(ss, task.time_limit)
    calls_after, checks_after = setup.counts()
    planner_checker_ms = 1000.0 * (setup.checker.seconds - seconds_before)
    graph = ob.PlannerData(si)
    planner.getPlannerData(graph)
    result = {
        "trial": task.index,
        "seed": task.seed,
        "status": int(status.getStatus().value),
        "solved": bool(ss.haveExactSolutionPath()),
        "approximate": bool(ss.haveSolutionPath() and not ss.haveExactSolutionPath()),
        "graph_states": int(graph.numVertices()),
        "methods": {},
    }
    raw = ss.getSolutionPath() if ss.haveSolutionPath() else None
    raw_rows = setup.to_array(raw) if raw is not None else None
    raw_xy = setup.xy(raw_rows).copy() if raw is not None else None
    exact = bool(raw is not None and setup.valid_exact(raw_rows))
    checks = checks_after - checks_before if checks_before is not None else None
    result["RRT"] = {
        "length": float(raw.length()) if raw is not None else math.nan,
        "time_ms": 1000.0 * float(ss.getLastPlanComputationTime()),
        "checker_ms": planner_checker_ms,
        "states": int(raw.getStateCount()) if raw is not None else 0,
        "checks": checks,
        "motion_checks": checks,
        "validity_calls": int(calls_after - calls_before),
        "valid": exact,
        "valid_own": bool(raw is not None and setup.valid_own(raw)),
        "valid_exact": exact,
        "collides_10x": setup.collides_10x(raw_rows) if raw is not None else None,
        "cache_hits": None,
    }
    # A fingerprint of the raw path's exact coordinates: two runs of the benchmark made the
    # same paths iff their fingerprints agree (the JSON keeps no waypoints).
    result["raw_path_sha1"] = hashlib.sha1(raw_rows.tobytes()).hexdigest() if raw is not None else None
    paths = {"RRT": raw_xy.tolist() if raw_xy is not None else None}
    if not result["solved"]:
        result["homotopic_length"] = math.nan
        if task.keep_paths:
            result["paths"] = paths
        return result
    # the taut string and the optimum bound a path's length only where it is a length in the map
    in_map = lengths_in_map(world, scene)
    result["homotopic_length"] = _taut_string_length(world, raw_xy) if in_map else math.nan
    for name in task.methods:
        try:
            record, xy = _measure(setup, raw, name, task, registry, task.seed, step=step)
        except Exception as exc:  # noqa: BLE001 - one broken method must not stop a sweep; it is reported
            record, xy = {"error": f"{type(exc).__name__}: {exc}"}, None
        result["methods"][name] = record
        paths[name] = xy.tolist() if xy is not None else None
    if task.budgets:
        result["budget"] = _budget_sweep(setup, raw, task, registry)
    if task.keep_paths:
        result["paths"] = paths
    return result


def budget_unit(cls):
    """The count budget a post-processor class takes (``"max_checks"`` or ``"max_calls"``), None if it takes none."""
    return next((unit for unit in cls.budgets if unit != "max_time"), None)


def budget_methods(methods, registry=None):
    """The methods among ``methods`` whose class takes a count budget (its ``budgets`` attribute)."""
    registry = _ptr_ompl_post_processors() if registry is None else registry
    return [name for name in methods if name in registry and budget_unit(registry[name]) is not None]


def _budget_sweep(setup, raw, task, registry):
    """``{method: {budget: record}}`` for every method taking a count budget, in its own unit ("none": unlimited)."""
    sweep = {}
    for name in budget_methods(task.methods, registry):
        unit = budget_unit(registry[name])
        sweep[name] = {}
        for budget in task.budgets:
            key = "none" if budget is None else str(budget)
            try:
                record, _ = _measure(setup, raw, name, task, registry, task.seed, {unit: budget})
            except Exception as exc:  # noqa: BLE001 - reported like a method's error
                record = {"error": f"{type(exc).__name__}: {exc}"}
            sweep[name][key] = record
    return sweep


def run_tasks(tasks, *, executor=None, progress=False):
    """Run every task, on ``executor`` (any ``concurrent.futures.Executor``) or inline; results in task order.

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
