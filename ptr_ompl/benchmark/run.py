"""The paper's experiment, extended: RRT's first path on each map, then every post-processor on it.

``ptr-ompl bench`` (no arguments) runs 100 trials on each of the four bundled
maps with seed 0 and prints, per map, the paper's table (path length and
planning time of RRT and RRT + PTR), an extended table with every
post-processor (PTR, OMPL's ``PathSimplifier`` methods, every other entry of
:data:`ptr_ompl.POST_PROCESSORS`) against the exact optimum and the taut
string of each raw path, and a line saying whether PTR's targets are met.

From Python::

    from ptr_ompl.benchmark import run_benchmark, format_tables
    result = run_benchmark(["map1", "map3"], trials=20, seed=0, jobs=2)
    for name, reason in result["config"].get("skipped_maps", {}).items():
        print(f"skipped {name}: {reason}")
    print(format_tables(result))

``result`` is the dict ``--json`` writes. Trial ``k`` uses seed ``seed + k``
(OMPL gets ``seed + k + 1``; see :mod:`ptr_ompl.benchmark.trials` for why serial,
parallel and Dask runs give the same paths). Parameters of OMPL's methods:
``ropeShortcutPath`` gets ``delta`` = half the map's step (15 px on the
bundled maps), ``simplify`` a budget of 1 ms; docs/results.md explains both.
"""

from __future__ import annotations

import hashlib
import json
import math
import numbers
import os
import platform
import sys
import time
from pathlib import Path

from .report import format_tables, summarize_budget, summarize_map, write_csv
from .setups import (CHECKERS, DEFAULT_RESOLUTION, check_checker, check_planner, check_resolution, check_robot,
                     lengths_in_map, make_scene, robot_config)
from .trials import OMPL_METHODS, TrialTask, available_methods, budget_methods, check_methods, run_tasks
from ..errors import ParameterError, StateSpaceError
from ..robots import needs_map

__all__ = ["run_benchmark", "format_tables", "add_arguments", "run_from_args", "write_json"]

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


def _load_worlds(maps):
    from ..maps import PolygonMap, bundled_map_names, load_map

    if maps is None:
        maps = bundled_map_names()
    if isinstance(maps, (str, Path, PolygonMap)):
        maps = [maps]
    worlds = []
    for item in maps:
        world = load_map(item)
        name = world.name or (Path(str(item)).stem if not isinstance(item, PolygonMap) else f"map{len(worlds) + 1}")
        worlds.append((name, world))
    names = [name for name, _ in worlds]
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise ParameterError(f"map name(s) {', '.join(duplicates)} given twice; every map needs its own name")
    if not worlds:
        raise ParameterError("no maps to run: give at least one bundled map name or map file")
    return worlds


def _rope_delta(world, rope_delta):
    if rope_delta is None:
        return DEFAULT_ROPE_DELTA_PER_STEP * world.step
    return _given_rope_delta(rope_delta)


def _given_rope_delta(rope_delta):
    """``--rope-delta`` checked; None (OMPL's default delta) where none is given."""
    if rope_delta is None:
        return None
    ok = isinstance(rope_delta, numbers.Real) and not isinstance(rope_delta, bool) and math.isfinite(rope_delta)
    if not ok or rope_delta <= 0:
        raise ParameterError(f"rope_delta {rope_delta!r} must be a finite length > 0 (map units)")
    return float(rope_delta)


def _make_executor(jobs, dask):
    """The executor for ``jobs``/``dask`` and a function that shuts it down (None, None: run inline)."""
    if dask is not None:
        try:
            from distributed import Client
        except ImportError:
            raise ParameterError("--dask needs the 'distributed' package: pip install 'ptr-ompl[dask]'") from None
        client = Client(dask)
        return client.get_executor(pure=False), client.close
    if jobs == 1:
        return None, None
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    # spawn, not fork: a forked OMPL/GEOS process may inherit held locks; every worker
    # builds its own OMPL objects anyway.
    pool = ProcessPoolExecutor(max_workers=jobs, mp_context=multiprocessing.get_context("spawn"))
    return pool, pool.shutdown


def _optimal_length(world):
    """The exact shortest path length, NaN when start and goal are not connected."""
    from ..errors import PathError
    from ..algorithms import shortest_path_length

    try:
        return float(shortest_path_length(world))
    except PathError:           # an unsolvable map: every trial fails, and there is no optimum
        return math.nan


def run_benchmark(maps=None, *, trials=DEFAULT_TRIALS, seed=DEFAULT_SEED, methods=None, jobs=DEFAULT_JOBS,
                  executor=None, progress=False, time_limit=DEFAULT_TIME_LIMIT, rope_delta=None,
                  simplify_time=DEFAULT_SIMPLIFY_TIME, keep_paths=False, dask=None, checker=None, resolution=None,
                  robot=None, planner=None, budget=None):
    """Run the benchmark; a JSON-ready dict ``{"config": ..., "maps": {name: ...}}``.

    Parameters
    ----------
    maps : sequence of str, Path or PolygonMap, optional
        Bundled map names or map files (default: the four bundled maps).
    trials : int, keyword-only
        Trials per map (default 100); trial ``k`` has seed ``seed + k``.
    seed : int, keyword-only
        First trial's seed (default 0).
    methods : sequence of str, optional, keyword-only
        Post-processors to run (default: all of ``trials.available_methods()``).
    jobs : int, keyword-only
        Worker processes (default 1: inline). Ignored when ``executor`` is given.
        The workers are spawned, so a script calling this with ``jobs > 1``
        needs the usual ``if __name__ == "__main__":`` guard.
    executor : concurrent.futures.Executor, optional, keyword-only
        Runs the trials (a ProcessPoolExecutor, Dask's ``client.get_executor()``, ...);
        the caller owns it.
    progress : bool, keyword-only
        Show a progress bar (only when stdout is a terminal).
    time_limit : float, keyword-only
        Seconds RRT may run per trial (default 10); no exact path by then is a failure.
    rope_delta : float or None, keyword-only
        ``ropeShortcutPath``'s delta in map units (default: half the map's step).
    simplify_time : float, keyword-only
        ``simplify(path, maxTime)``'s budget in seconds (default 0.001).
    keep_paths : bool, keyword-only
        Keep every trial's waypoints in ``maps[name]["runs"][k]["paths"]`` (for figures).
    dask : str or None, keyword-only
        Address of a Dask scheduler to run the trials on (needs ``distributed``).
    checker : {"exact", "si", "discrete", "raster"} or None, keyword-only
        The checkers every trial plans and post-processes with (default ``exact``; see
        :mod:`ptr_ompl.benchmark.setups`); a ``robot`` implies ``discrete``. ``raster`` needs
        image maps: their pixel grid, one lookup per state, behind OMPL's discrete validator.
    resolution : float or None, keyword-only
        OMPL's validity-checking resolution for ``discrete`` and ``raster`` (default 0.01, OMPL's own,
        or the robot scene's own ``resolution`` where it recommends one: the Panda's 0.005).
    robot : str, sequence of str, (float, float) or None, keyword-only
        ``--robot``'s words: ``"box 20 10"`` (``(20, 10)`` is short for it), ``"car dubins 20"``, ... (the kinds
        of :data:`ptr_ompl.robots.ROBOT_KINDS`): plan in the scene's space, states checked exactly by the
        scene, motions by OMPL's discrete validator.
    planner : str or None, keyword-only
        An ``ompl.geometric`` planner name (default ``RRT``); range = the map's step where it has one.
    budget : sequence of int (or None: unlimited), True, or None, keyword-only
        The ``max_checks`` values to sweep for the post-processors that take it
        (True: :data:`DEFAULT_BUDGETS`); None: no sweep.

    Returns
    -------
    dict
        ``maps[name]`` holds ``optimal_length``, ``trials``, ``failures``, ``methods``
        (``"RRT"``, ``"PTR"``, OMPL's names, ...: length, time, states, checks, validity
        statistics) and ``runs`` (every trial's raw records).
    """
    from ..adapters import MAX_SEED

    trials = _count(trials, "trials", 1)
    seed = _count(seed, "seed", 0)
    if seed + trials - 1 > MAX_SEED:
        raise ParameterError(f"seed {seed} + {trials} trials exceeds the largest seed {MAX_SEED}")
    jobs = _count(jobs, "jobs", 1)
    time_limit = _seconds(time_limit, "time_limit")
    simplify_time = _seconds(simplify_time, "simplify_time", allow_zero=True)
    chosen = check_methods(methods, available_methods())
    robot = check_robot(robot)
    checker = check_checker(checker, robot)
    given_resolution = resolution
    planner = check_planner(planner)
    budgets = _budgets(budget)
    mapless = robot is not None and not needs_map(robot)
    worlds = [(robot[0], None)] if mapless else _load_worlds(maps)
    # every scene is built here once, so a bad kind, argument or query fails before any trial runs; a
    # map in which the robot has no valid start and goal (an arm that cannot reach) is reported and skipped
    scenes, skipped = {}, {}
    for name, world in worlds:
        try:
            scenes[name] = make_scene(world, robot)
        except StateSpaceError as error:
            skipped[name] = str(error)
    if skipped and not scenes:
        raise StateSpaceError("; ".join(f"{name}: {reason}" for name, reason in skipped.items()))
    worlds = [(name, world) for name, world in worlds if name in scenes]
    # a scene may recommend its own resolution (the Panda's: OMPL's 0.01 lets the hand move more than a
    # board's thickness between checked states); --resolution overrides it
    recommended = {getattr(scene, "resolution", None) for scene in scenes.values() if scene is not None}
    if given_resolution is None and len(recommended) == 1 and None not in recommended:
        given_resolution = recommended.pop()
    resolution = check_resolution(given_resolution)
    in_map = {name: lengths_in_map(world, scenes[name]) for name, world in worlds}
    deltas = {name: _rope_delta(world, rope_delta) if in_map[name] else _given_rope_delta(rope_delta)
              for name, world in worlds}
    tasks = []
    for name, world in worlds:
        data = world.to_dict() if world is not None else None
        if world is not None and world.raster is not None:      # the pixel grid travels with the map
            data["raster"] = world.raster.to_dict()
        key = hashlib.sha1(json.dumps(data, sort_keys=True).encode()).hexdigest()
        tasks += [TrialTask(name, data, key, k, seed + k, chosen, time_limit, deltas[name], simplify_time,
                            keep_paths, checker, resolution, robot, planner, budgets) for k in range(trials)]
    optimal = {name: _optimal_length(world) if in_map[name] else math.nan for name, world in worlds}
    owned_shutdown = None
    if executor is None:
        executor, owned_shutdown = _make_executor(jobs, dask)
    started = time.perf_counter()
    try:
        runs = run_tasks(tasks, executor=executor, progress=progress)
    finally:
        if owned_shutdown is not None:
            owned_shutdown()
    wall = time.perf_counter() - started
    result = {"config": _config(worlds, trials, seed, chosen, jobs, executor, time_limit, deltas,
                                rope_delta, simplify_time, wall), "maps": {}}
    result["config"].update(_setup_config(checker, resolution, robot, planner, budgets, chosen))
    result["config"].update(robot_config(robot, planner, worlds, scenes, in_map, rope_delta, maps))
    result["config"]["skipped_maps"] = skipped
    for name, world in worlds:
        map_runs = [r for task, r in zip(tasks, runs) if task.map_name == name]
        entry = summarize_map(map_runs, chosen, optimal[name])
        entry["map"] = world.to_dict() if world is not None else None
        entry["units"] = scenes[name].units if scenes[name] is not None else world.units
        entry["runs"] = map_runs
        if budgets:
            entry["budget"] = summarize_budget(map_runs)
        result["maps"][name] = entry
    return result


def _budgets(budget):
    """The sweep's max_checks values as a tuple (None = unlimited), empty for no sweep."""
    if budget is None or budget is False:
        return ()
    if budget is True:
        return DEFAULT_BUDGETS
    values = [None if value is None else _count(value, "budget", 1) for value in budget]
    return tuple(sorted({v for v in values if v is not None})) + ((None,) if None in values or not values else ())


def _setup_config(checker, resolution, robot, planner, budgets, methods):
    config = {
        "checker": checker,
        "resolution": resolution if checker in ("discrete", "raster") else None,
        "robot": " ".join(robot) if robot is not None else None,
        "planner": (f"ompl.geometric.{planner}, range = map step where it has one, until its first exact "
                    "solution or the time limit"),
        "planner_name": planner,
        "state_space": "R^2",
    }
    if budgets:
        config["budgets"] = ["none" if b is None else b for b in budgets]
        config["budget_methods"] = budget_methods(methods)
    return config


def _package_version(name):
    from importlib import metadata

    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return "unknown"


def _config(worlds, trials, seed, methods, jobs, executor, time_limit, deltas, rope_delta, simplify_time, wall):
    from ..version import __version__

    rule = (f"{DEFAULT_ROPE_DELTA_PER_STEP:g} x map step" if rope_delta is None else f"{rope_delta:g}")
    if all(delta is None for delta in deltas.values()):
        rule = "OMPL's default (1.0 in the space's distance)"
    present = [(name, world) for name, world in worlds if world is not None]
    return {
        "maps": [name for name, _ in worlds],
        "map_files": {name: str(world.source) if world.source is not None else None for name, world in present},
        "map_steps": {name: world.step for name, world in present},
        "map_units": {name: world.units for name, world in present},
        "trials": trials,
        "seed": seed,
        "seeding": "trial k: ptr_ompl seed seed + k, i.e. ompl.util.RNG.setSeed(seed + k + 1) before the "
                   "trial's objects exist; each post-processor reseeded from (trial seed, its name)",
        "planner": "ompl.geometric.RRT, range = map step, default goal bias, first exact solution",
        "time_limit": time_limit,
        "methods": ["RRT", *methods],
        "rope_delta": rule,
        "rope_delta_px": deltas,
        "simplify_time": simplify_time,
        "jobs": jobs,
        "executor": type(executor).__name__ if executor is not None else "inline",
        "wall_time_s": wall,
        "ptr_ompl_version": __version__,
        "ompl_version": _package_version("ompl"),
        "python": sys.version.split()[0],
        "platform": platform.platform(),
    }


def write_json(result, filename):
    """Write ``result`` as JSON (without the waypoint lists kept for figures); NaN becomes null."""

    def clean(value):
        if isinstance(value, float) and not math.isfinite(value):
            return None
        if isinstance(value, dict):
            return {k: clean(v) for k, v in value.items() if k != "paths"}
        if isinstance(value, (list, tuple)):
            return [clean(v) for v in value]
        return value

    Path(filename).write_text(json.dumps(clean(result), indent=1) + "\n", encoding="utf-8")


def add_arguments(parser):
    """Add ``ptr-ompl bench``'s options to an argparse (sub)parser.

    Imports no post-processor module: building the parser must not fail (or slow
    down ``ptr-ompl demo``) because of one of them; ``--methods`` is checked when the
    benchmark runs.
    """
    parser.add_argument("--maps", nargs="+", metavar="NAME_OR_FILE", default=None,
                        help="bundled map names or map files (default: map1 .. map4)")
    parser.add_argument("--trials", type=int, default=DEFAULT_TRIALS, help="trials per map (default 100)")
    parser.add_argument("--seed", type=int, default=DEFAULT_SEED, help="seed of trial 0; trial k uses seed + k")
    parser.add_argument("--jobs", type=int, default=DEFAULT_CLI_JOBS,
                        help=f"worker processes (default {DEFAULT_CLI_JOBS}; 1 runs inline)")
    parser.add_argument("--dask", metavar="ADDRESS", default=None,
                        help="run the trials on a Dask scheduler (needs the 'dask' extra)")
    parser.add_argument("--methods", nargs="+", metavar="METHOD", default=None,
                        help="post-processors to run (default: all): PTR, OMPL's " + ", ".join(OMPL_METHODS)
                        + " and every other entry of ptr_ompl.POST_PROCESSORS")
    parser.add_argument("--time-limit", type=float, default=DEFAULT_TIME_LIMIT, help="RRT seconds per trial")
    parser.add_argument("--rope-delta", type=float, default=None,
                        help="ropeShortcutPath delta in map units (default: half the map's step)")
    parser.add_argument("--simplify-time", type=float, default=DEFAULT_SIMPLIFY_TIME,
                        help="simplify(path, maxTime) budget in s (default 0.001)")
    parser.add_argument("--checker", choices=CHECKERS, default=None,
                        help="exact (default): polygon checkers and the post-processors' fast path; si: the exact "
                        "tests behind si.checkMotion; discrete: OMPL's DiscreteMotionValidator at --resolution; "
                        "raster (image maps): one pixel lookup per state behind that validator, as OMPL's demos")
    parser.add_argument("--resolution", type=float, default=None,
                        help=f"validity-checking resolution of --checker discrete (default {DEFAULT_RESOLUTION:g}, "
                        "OMPL's)")
    parser.add_argument("--robot", nargs="+", metavar=("KIND", "ARGS"), default=None,
                        help="plan for a robot: box W H (SE(2); W H alone is short for it), car dubins|reeds RADIUS "
                        "(a car one map step long, turning radius in map units), arm N, panda [URDF] [query=NAME], "
                        "rod, chain N (OMPL's KinematicChainBenchmark); states checked exactly, motions by OMPL's "
                        "discrete validator")
    parser.add_argument("--planner", metavar="NAME", default=None,
                        help="an ompl.geometric planner (default RRT; RRTConnect, PRM, KPIECE1, BITstar, ...)")
    parser.add_argument("--budget", nargs="*", type=int, metavar="MAX_CHECKS", default=None,
                        help="sweep max_checks of the post-processors that take it (no values: "
                        + ", ".join("unlimited" if b is None else str(b) for b in DEFAULT_BUDGETS) + ")")
    parser.add_argument("--json", metavar="FILE", default=None, help="write the results as JSON")
    parser.add_argument("--csv", metavar="FILE", default=None, help="write one row per map, trial and method")
    parser.add_argument("--ompl-log", metavar="FILE", default=None,
                        help="write OMPL benchmark logs for ompl_benchmark_statistics (one per map)")
    parser.add_argument("--figures", metavar="DIR", default=None, help="write PNG figures per map")
    parser.add_argument("--markdown", metavar="FILE", default=None,
                        help="write a results document (e.g. docs/results.md)")
    return parser


def _check_output(filename, what, *, directory=False):
    """Refuse an output path that cannot be written, before the run rather than after it."""
    if filename is None:
        return
    path = Path(filename)
    if not directory and path.is_dir():
        raise ParameterError(f"{what} {filename!r} is a directory; give a file name")
    if directory and path.exists() and not path.is_dir():
        raise ParameterError(f"{what} {filename!r} exists and is not a directory")
    parent = path if directory else path.parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ParameterError(f"{what} {filename!r}: cannot create its directory ({exc.strerror})") from None


def _write_outputs(result, args):
    """Write every file the options ask for; the paths written."""
    written = []
    if args.json:
        write_json(result, args.json)
        written.append(args.json)
    if args.csv:
        write_csv(result, args.csv)
        written.append(args.csv)
    if args.ompl_log:
        from .ompl_log import write_ompl_logs

        written += [str(p) for p in write_ompl_logs(result, args.ompl_log)]
    if args.figures:
        from .figures import write_figures

        written += [str(p) for p in write_figures(result, args.figures)]
    if args.markdown:
        from .markdown import write_markdown

        write_markdown(result, args.markdown, command=_command_line())
        written.append(args.markdown)
    return written


def run_from_args(args):
    """``ptr-ompl bench``: run, print the tables, write the requested files; exit status 0."""
    started = time.perf_counter()
    for option in ("json", "csv", "ompl_log", "markdown"):
        _check_output(getattr(args, option), "--" + option.replace("_", "-"))
    _check_output(args.figures, "--figures", directory=True)
    if args.figures:
        try:
            import matplotlib  # noqa: F401  (checked before a long run, not after it)
        except ImportError:
            raise ParameterError("--figures needs matplotlib: pip install 'ptr-ompl[plot]'") from None
    result = run_benchmark(args.maps, trials=args.trials, seed=args.seed, methods=args.methods, jobs=args.jobs,
                           progress=True, time_limit=args.time_limit, rope_delta=args.rope_delta,
                           simplify_time=args.simplify_time, keep_paths=args.figures is not None,
                           dask=args.dask, checker=args.checker, resolution=args.resolution, robot=args.robot,
                           planner=args.planner, budget=_cli_budget(args.budget))
    for name, reason in result["config"].get("skipped_maps", {}).items():
        print(f"skipped {name}: {reason}")
    print(format_tables(result))
    try:
        written = _write_outputs(result, args)
    except OSError as exc:
        raise ParameterError(f"cannot write {exc.filename!r}: {exc.strerror}") from None
    for path in written:
        print(f"wrote {path}")
    print(f"wall time {time.perf_counter() - started:.1f} s")
    return 0


def _cli_budget(values):
    """``--budget`` alone sweeps the defaults; ``--budget 100 300`` those values and unlimited."""
    if values is None:
        return None
    return True if not values else [*values, None]


def _command_line():
    """The ``ptr-ompl bench ...`` command being run, for the results document."""
    import shlex

    argv = sys.argv[1:]
    rest = argv[argv.index("bench") + 1:] if "bench" in argv else []
    return " ".join(["ptr-ompl", "bench", *map(shlex.quote, rest)])
