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
    for name, reason in [*result["config"].get("skipped_maps", {}).items(),
                         *result["config"].get("skipped_problems", {}).items()]:
        print(f"skipped {name}: {reason}")
    print(format_tables(result))

or, with the options made (and checked) first,
``run_benchmark(["map1"], BenchOptions(trials=20, checker="discrete"))``
(:class:`~ptr_ompl.benchmark.options.BenchOptions` lists them all).
``result`` is what ``--json`` writes: ``result["maps"][name]["runs"]`` holds each
trial's :class:`~ptr_ompl.benchmark.records.TrialRecord`, the schema every
writer reads. Trial ``k`` uses seed ``seed + k``
(OMPL gets ``seed + k + 1``; see :mod:`ptr_ompl.benchmark.trials` for why serial,
parallel and Dask runs give the same paths). Parameters of OMPL's methods:
``ropeShortcutPath`` gets ``delta`` = half the map's step (15 px on the
bundled maps), ``simplify`` a budget of 1 ms; docs/results.md explains both.
"""

from __future__ import annotations

import json
import math
import platform
import sys
import time
from dataclasses import replace
from pathlib import Path

from .options import (DEFAULT_BUDGETS, DEFAULT_CLI_JOBS, DEFAULT_ROPE_DELTA_PER_STEP, DEFAULT_SEED, DEFAULT_SIMPLIFY_TIME,
                      DEFAULT_TIME_LIMIT, DEFAULT_TRIALS, BenchOptions)
from .records import TrialRecord
from .report import format_tables, summarize_budget, summarize_map, write_csv
from .setups import CHECKERS, DEFAULT_RESOLUTION, check_resolution, lengths_in_map, make_scene, robot_config
from .methods import PEER_METHODS
from .trials import OMPL_METHODS, BenchMap, TrialTask, budget_methods, run_tasks
from ..errors import ParameterError, StateSpaceError
from ..robots import needs_map

__all__ = ["run_benchmark", "format_tables", "add_arguments", "run_from_args", "write_json", "read_json"]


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


def run_benchmark(maps=None, options=None, *, executor=None, progress=False, **settings):
    """Run the benchmark; ``{"config": ..., "maps": {name: ...}}``, what ``--json`` writes.

    Parameters
    ----------
    maps : sequence of str, Path or PolygonMap, optional
        Bundled map names or map files (default: the four bundled maps). A robot that brings its own
        world (``robot="rod"``) runs as one map named after its kind.
    options : BenchOptions, optional
        The run's options (:class:`~ptr_ompl.benchmark.options.BenchOptions`; default: its defaults).
    executor : concurrent.futures.Executor, optional, keyword-only
        Runs the trials (a ProcessPoolExecutor, Dask's ``client.get_executor()``, ...);
        the caller owns it. Without one, ``jobs`` worker processes (or ``dask``) run them.
    progress : bool, keyword-only
        Show a progress bar (only when stdout is a terminal).
    **settings
        Any field of :class:`~ptr_ompl.benchmark.options.BenchOptions` (``trials=20, seed=0, jobs=2``,
        ``methods=["PTR"]``, ``checker="discrete"``, ``robot="box 20 10"``, ``budget=True``, ...): the
        options are made from them (over ``options`` when both are given) and checked once, before
        anything runs.

    Returns
    -------
    dict
        ``config`` (every setting of the run, the seeding rule, versions) and ``maps[name]``:
        ``optimal_length``, ``trials``, ``failures``, ``methods`` (per-method summaries:
        ``"RRT"`` for the planner, ``"PTR"``, OMPL's names, ...: length, time, states, checks,
        validity statistics), ``budget`` (with a sweep) and ``runs``, every trial's
        :class:`~ptr_ompl.benchmark.records.TrialRecord`.
    """
    if options is not None and not isinstance(options, BenchOptions):
        raise ParameterError(f"options {options!r} must be a BenchOptions (or give its fields as keywords: "
                             "trials=..., seed=..., ...)")
    options = BenchOptions(**settings) if options is None else replace(options, **settings)
    robot = options.robot
    problem_set = None
    if options.problems is not None:
        if maps is not None:
            raise ParameterError("--maps does not apply to --problems: each family of the problem set is a map")
        problem_set = ProblemSetRun(options)
        worlds, scenes, skipped = [(family, None) for family in problem_set.families], problem_set.scenes, {}
    else:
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
    # board's thickness between checked states); the resolution given overrides it
    resolution = options.resolution
    recommended = {getattr(scene, "resolution", None) for scene in scenes.values() if scene is not None}
    if resolution is None and len(recommended) == 1 and None not in recommended:
        resolution = recommended.pop()
    options = replace(options, resolution=check_resolution(resolution))
    in_map = {name: lengths_in_map(world, scenes[name]) for name, world in worlds}
    deltas = {name: options.rope_delta_for(world, in_map[name]) for name, world in worlds}
    if problem_set is not None:
        tasks = problem_set.tasks(options)
    else:
        bench_maps = [BenchMap.of(name, world) for name, world in worlds]
        tasks = [TrialTask(bench_map, k, options) for bench_map in bench_maps for k in range(options.trials)]
    optimal = {name: _optimal_length(world) if in_map[name] else math.nan for name, world in worlds}
    owned_shutdown = None
    if executor is None:
        executor, owned_shutdown = _make_executor(options.jobs, options.dask)
    started = time.perf_counter()
    try:
        runs = run_tasks(tasks, executor=executor, progress=progress)
    finally:
        if owned_shutdown is not None:
            owned_shutdown()
    wall = time.perf_counter() - started
    config = _config(worlds, options, executor, deltas, wall)
    config.update(_setup_config(options))
    config.update(robot_config(robot, options.planner, worlds, scenes, in_map, options.rope_delta, maps))
    config["skipped_maps"] = skipped
    if problem_set is not None:
        config.update(problem_set.config(config))
    result = {"config": config, "maps": {}}
    for name, world in worlds:
        map_runs = [r for task, r in zip(tasks, runs) if task.map.name == name]
        entry = summarize_map(map_runs, options.methods, optimal[name])
        entry["map"] = world.to_dict() if world is not None else None
        entry["units"] = scenes[name].units if scenes[name] is not None else world.units
        entry["runs"] = map_runs
        if options.budget:
            entry["budget"] = summarize_budget(map_runs)
        result["maps"][name] = entry
    return result


class ProblemSetRun:
    """A problem set as a run's maps (:class:`~ptr_ompl.benchmark.options.BenchOptions`' ``problems``): its
    families, each a map whose trials are its problems, screened first.

    Every picked problem is read (a malformed file raises MoveItError) and built once in the parent
    process (:func:`~ptr_ompl.robots.moveit_scene.screen_problems`, under the run's URDF and SRDF):
    a problem whose start or goal is invalid under the run's checker is reported in ``skipped`` and
    runs no trial. ``scenes`` holds each family's first valid problem's scene (closed: what the
    run's configuration reads of a scene, its kind, space, units and joint limits).
    """

    def __init__(self, options: BenchOptions) -> None:
        from ..errors import MoveItError
        from ..robots.moveit_scene import MoveItScene, screen_problems
        from ..robots.problem_set import read_problem_set

        if options.problems is None:
            raise ParameterError("a problem-set run needs options.problems (--problems PATH)")
        picked = read_problem_set(options.problems, families=options.families, count=options.count)
        valid, rejected = screen_problems(picked, urdf=options.urdf, srdf=options.srdf)
        self.skipped = {problem.name: faults[0] for problem, faults in rejected}
        if not valid:
            raise MoveItError(f"{options.problems}: no problem picked has a valid start and goal under this robot "
                              f"model (first: {next(iter(self.skipped.values()))})")
        self.picked: dict[str, list] = {}
        for problem in picked:
            self.picked.setdefault(problem.family, []).append(problem)
        names = {problem.name for problem in valid}
        self.valid = {family: [k for k, p in enumerate(problems) if p.name in names]
                      for family, problems in self.picked.items()}
        self.families = [family for family in self.picked if self.valid[family]]
        self.scenes = {}
        for family in self.families:
            first = self.picked[family][self.valid[family][0]]
            with MoveItScene.from_problem(first, urdf=options.urdf, srdf=options.srdf) as scene:
                self.scenes[family] = scene
        self.options = options

    def tasks(self, options):
        """One trial per valid problem, family by family: trial ``k`` is the family's ``k``-th picked problem."""
        tasks = []
        for family in self.families:
            bench_map = BenchMap(family, None, f"problems:{family}", tuple(self.picked[family]))
            tasks += [TrialTask(bench_map, k, options) for k in self.valid[family]]
        return tasks

    def config(self, config):
        """The run's ``config`` entries of the problem set (over the robot's in ``config``): where it is, what was
        picked and skipped, the robot model (URDF, SRDF, the planned joints' limits)."""
        scene = next(iter(self.scenes.values()))
        options = self.options
        not_applicable = ["--maps and --trials (a problem set: each family is a map, each of its problems one trial "
                          "with seed + its index in the family)"]
        not_applicable += [item for item in config.get("not_applicable", []) if not item.startswith("--maps")]
        return {
            "robot_kind": f"panda on MoveIt problems ({scene.urdf.name})",
            "not_applicable": not_applicable,
            "problem_set": options.problems,
            "families": {family: [p.name for p in self.picked[family]] for family in self.picked},
            "count": options.count,
            "skipped_problems": self.skipped,
            "urdf": str(scene.urdf),
            "srdf": options.srdf,
            "joint_limits": {name: list(limits) for name, limits in zip(scene.joint_names, scene.limits)},
            "scene_notes": list(scene.notes),
        }


def _setup_config(options):
    checker = options.checker
    config = {
        "checker": checker,
        "resolution": options.resolution if checker in ("discrete", "raster") else None,
        "robot": " ".join(options.robot) if options.robot is not None else None,
        "planner": (f"ompl.geometric.{options.planner}, range = map step where it has one, until its first exact "
                    "solution or the time limit"),
        "planner_name": options.planner,
        "state_space": "R^2",
    }
    if options.budget:
        config["budgets"] = ["none" if b is None else b for b in options.budget]
        config["budget_methods"] = budget_methods(options.methods)
    peers = [name for name in options.methods if name in PEER_METHODS]
    if peers:
        from .peers import PEERS

        config["peers"] = {name: PEERS[name].description for name in peers}
    return config


def _package_version(name):
    from importlib import metadata

    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return "unknown"


def _config(worlds, options, executor, deltas, wall):
    from ..version import __version__

    rule = f"{DEFAULT_ROPE_DELTA_PER_STEP:g} x map step" if options.rope_delta is None else f"{options.rope_delta:g}"
    if all(delta is None for delta in deltas.values()):
        rule = "OMPL's default (1.0 in the space's distance)"
    present = [(name, world) for name, world in worlds if world is not None]
    return {
        "maps": [name for name, _ in worlds],
        "map_files": {name: str(world.source) if world.source is not None else None for name, world in present},
        "map_steps": {name: world.step for name, world in present},
        "map_units": {name: world.units for name, world in present},
        "trials": options.trials,
        "seed": options.seed,
        "seeding": "trial k: ptr_ompl seed seed + k, i.e. ompl.util.RNG.setSeed(seed + k + 1) before the "
                   "trial's objects exist; each post-processor reseeded from (trial seed, its name)",
        "time_limit": options.time_limit,
        "methods": ["RRT", *options.methods],
        "rope_delta": rule,
        "rope_delta_px": deltas,
        "simplify_time": options.simplify_time,
        "jobs": options.jobs,
        "executor": type(executor).__name__ if executor is not None else "inline",
        "wall_time_s": wall,
        "ptr_ompl_version": __version__,
        "ompl_version": _package_version("ompl"),
        "python": sys.version.split()[0],
        "platform": platform.platform(),
    }


def _plain(value):
    """``value`` as JSON: every TrialRecord as its dict (no kept waypoints), NaN and infinities as None."""
    if isinstance(value, TrialRecord):
        value = value.to_dict()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def write_json(result, filename):
    """Write ``result`` as JSON: the records as plain dicts, without the waypoints kept for figures; NaN is null."""
    Path(filename).write_text(json.dumps(_plain(result), indent=1) + "\n", encoding="utf-8")


def read_json(filename):
    """A result :func:`write_json` wrote, every trial read back into a TrialRecord (the summaries as written)."""
    result = json.loads(Path(filename).read_text(encoding="utf-8"))
    for entry in result["maps"].values():
        entry["runs"] = [TrialRecord.from_dict(run) for run in entry.get("runs", [])]
    return result


def add_arguments(parser):
    """Add ``ptr-ompl bench``'s options to an argparse (sub)parser.

    Imports no post-processor module: building the parser must not fail (or slow
    down ``ptr-ompl demo``) because of one of them; ``--methods`` is checked when the
    benchmark runs.
    """
    parser.add_argument("--maps", nargs="+", metavar="NAME_OR_FILE", default=None,
                        help="bundled map names or map files (default: map1 .. map4)")
    parser.add_argument("--trials", type=int, default=None, help=f"trials per map (default {DEFAULT_TRIALS})")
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
    parser.add_argument("--problems", metavar="PATH", default=None,
                        help="a problem set: a folder of MoveIt sceneNNNN.yaml/requestNNNN.yaml files or "
                        "MotionBenchMaker's problems.tar.bz2 (with --robot panda [URDF]); each family is a map, each "
                        "problem one trial")
    parser.add_argument("--families", nargs="+", metavar="FAMILY", default=None,
                        help="the problem set's families to run (box,table_pick or box table_pick; default all)")
    parser.add_argument("--count", type=int, default=None,
                        help="the first COUNT problems of each family (default all)")
    parser.add_argument("--srdf", metavar="FILE", default=None,
                        help="MoveIt's SRDF for --problems: its disable_collisions pairs and groups")
    parser.add_argument("--planner", metavar="NAME", default=None,
                        help="an ompl.geometric planner (default RRT; RRTConnect, PRM, KPIECE1, BITstar, ...)")
    parser.add_argument("--budget", nargs="*", type=int, metavar="MAX_CHECKS", default=None,
                        help="sweep the count budget of the post-processors that take one (max_checks; TautDropIn's max_calls) "
                        "(no values: "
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
    result = run_benchmark(args.maps, BenchOptions.from_args(args), progress=True)
    for name, reason in [*result["config"].get("skipped_maps", {}).items(),
                         *result["config"].get("skipped_problems", {}).items()]:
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


def _command_line():
    """The ``ptr-ompl bench ...`` command being run, for the results document."""
    import shlex

    argv = sys.argv[1:]
    rest = argv[argv.index("bench") + 1:] if "bench" in argv else []
    return " ".join(["ptr-ompl", "bench", *map(shlex.quote, rest)])
