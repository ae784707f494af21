"""One benchmark trial, and running many of them on any ``concurrent.futures.Executor``.

A trial plans once with stock OMPL ``og.RRT`` on a map's
:meth:`~ptr_ompl.maps.polygon_map.PolygonMap.simple_setup` (range = the map's step,
OMPL's default goal bias) until its first exact solution, then hands every
post-processor its own copy of that raw path and records, for each, the
length, its own time, the state count, the motion checks it spent and whether
the result is valid under the exact checker (``world.path_free``).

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

from ..errors import ParameterError

__all__ = [
    "OMPL_METHODS",
    "TrialTask",
    "available_methods",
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
    "simplify",
    "simplifyMax",
)

_TRIAL_LOCK = threading.Lock()
_WORLD_CACHE = {}
_WORLD_CACHE_SIZE = 8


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

    ``rope_delta`` is ``ropeShortcutPath``'s ``delta`` in map units;
    ``simplify_time`` the budget in seconds given to ``simplify(path, maxTime)``;
    ``keep_paths`` returns the waypoints of the raw path and of every result.
    """

    map_name: str
    map_data: dict
    map_key: str
    index: int
    seed: int
    methods: tuple
    time_limit: float
    rope_delta: float
    simplify_time: float
    keep_paths: bool = False


def _world(task):
    world = _WORLD_CACHE.get(task.map_key)
    if world is None:
        from ..maps import PolygonMap

        if len(_WORLD_CACHE) >= _WORLD_CACHE_SIZE:
            _WORLD_CACHE.clear()
        world = _WORLD_CACHE[task.map_key] = PolygonMap.from_dict(task.map_data, source=task.map_name)
    return world


def _ompl_call(name, task):
    """``f(simplifier, path)`` running OMPL's method ``name`` with the benchmark's parameters."""
    if name == "ropeShortcutPath":
        return lambda ps, path: ps.ropeShortcutPath(path, task.rope_delta)
    if name == "simplify":
        return lambda ps, path: ps.simplify(path, task.simplify_time)
    return lambda ps, path: getattr(ps, name)(path)


def _measure(world, si, validator, raw, name, task, registry, trial_seed):
    """Run post-processor ``name`` on a copy of ``raw``; its record (and its waypoints)."""
    from ompl import geometric as og

    from ..adapters import path_to_array, seed_ompl

    seed_ompl(method_seed(trial_seed, name))
    path = og.PathGeometric(raw)            # the copy constructor clones every state
    stats = None
    if name in OMPL_METHODS:
        simplifier = og.PathSimplifier(si)
        call = _ompl_call(name, task)
        before = validator.checks
        start = time.perf_counter()
        call(simplifier, path)
        elapsed = time.perf_counter() - start
        checks = validator.checks - before
    else:
        processor = registry[name](si)
        before = validator.checks
        start = time.perf_counter()
        processor.rewire(path)
        elapsed = time.perf_counter() - start
        stats = processor.last_stats
        # On a polygon map ptr_ompl's post-processors test segments in vectorized
        # batches, past the validator: their own counters hold those tests.
        checks = validator.checks - before + stats.checks + stats.input_checks
    xy = path_to_array(path)
    record = {
        "length": float(path.length()),
        "time_ms": 1000.0 * elapsed,
        "states": int(path.getStateCount()),
        "checks": int(checks),
        "valid": bool(world.path_free(xy)),
    }
    if stats is not None:
        record["input_checks"] = int(stats.input_checks)
    return record, xy


def run_trial(task):
    """Run one trial; a JSON-ready dict (plus ``paths`` when ``task.keep_paths``).

    An approximate solution (or none) within ``task.time_limit`` makes the
    trial a failure: ``solved`` is False and no post-processor runs. A
    post-processor that raises is recorded with its error message instead of
    stopping the benchmark.
    """
    with _TRIAL_LOCK:
        return _run_trial(task)


def _run_trial(task):
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    from ..algorithms import homotopic_shortest_path_length
    from ..adapters import path_to_array, seed_ompl

    ou.setLogLevel(ou.LogLevel.LOG_WARN)
    registry = _ptr_ompl_post_processors()
    world = _world(task)
    seed_ompl(task.seed)
    ss = world.simple_setup()
    si = ss.getSpaceInformation()
    validator = si.getMotionValidator()
    planner = og.RRT(si)
    planner.setRange(world.step)
    ss.setPlanner(planner)
    ss.setup()
    before = validator.checks
    status = ss.solve(task.time_limit)
    rrt_checks = validator.checks - before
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
    raw_xy = path_to_array(raw) if raw is not None else None
    result["RRT"] = {
        "length": float(raw.length()) if raw is not None else math.nan,
        "time_ms": 1000.0 * float(ss.getLastPlanComputationTime()),
        "states": int(raw.getStateCount()) if raw is not None else 0,
        "checks": int(rrt_checks),
        "valid": bool(raw_xy is not None and world.path_free(raw_xy)),
    }
    # A fingerprint of the raw path's exact coordinates: two runs of the benchmark made the
    # same paths iff their fingerprints agree (the JSON keeps no waypoints).
    result["raw_path_sha1"] = hashlib.sha1(raw_xy.tobytes()).hexdigest() if raw_xy is not None else None
    paths = {"RRT": raw_xy.tolist() if raw_xy is not None else None}
    if not result["solved"]:
        result["homotopic_length"] = math.nan
        if task.keep_paths:
            result["paths"] = paths
        return result
    result["homotopic_length"] = float(homotopic_shortest_path_length(world, raw_xy))
    for name in task.methods:
        try:
            record, xy = _measure(world, si, validator, raw, name, task, registry, task.seed)
        except Exception as exc:  # noqa: BLE001 - one broken method must not stop a sweep; it is reported
            record, xy = {"error": f"{type(exc).__name__}: {exc}"}, None
        result["methods"][name] = record
        paths[name] = xy.tolist() if xy is not None else None
    if task.keep_paths:
        result["paths"] = paths
    return result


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
