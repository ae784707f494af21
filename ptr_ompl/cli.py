"""The ``ptr-ompl`` command line (also ``python -m ptr_ompl``).

Subcommands: ``demo`` plans once on a map and prints the RRT and PTR lengths;
``bench`` runs the paper's benchmark (see :mod:`ptr_ompl.benchmark`);
``convert`` writes any map (an image, a ROS YAML, a JSON map) as a
self-contained JSON polygon map. Bad input prints one line on stderr and
exits with status 2, never a traceback.
"""

from __future__ import annotations

import argparse
import math
import sys

from .errors import ParameterError, PtrOmplError

__all__ = ["main", "build_parser"]

EXIT_USAGE = 2
DEFAULT_DEMO_MAP = "map1"
DEFAULT_SEED = 0
DEFAULT_TIME_LIMIT = 10.0


def _seconds(text):
    """argparse type of a time limit: a finite number of seconds > 0."""
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"time limit {text!r} must be a finite number of seconds > 0")
    return value


class _OneLineParser(argparse.ArgumentParser):
    """argparse that reports a usage error in one line (and exit status 2)."""

    def error(self, message):
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")


def _run_demo(args):
    from ompl import geometric as og
    from ompl import util as ou

    from .adapters import seed_ompl
    from .maps import load_map
    from .postprocessors import PostTriangularRewiring

    ou.setLogLevel(ou.LogLevel.LOG_WARN)
    world = load_map(args.map, start=args.start, goal=args.goal)
    unit = _unit(world)
    seed_ompl(args.seed)
    ss = world.simple_setup()
    si = ss.getSpaceInformation()
    planner = og.RRT(si)
    planner.setRange(world.step)
    ss.setPlanner(planner)
    ss.solve(args.time_limit)
    if not ss.haveExactSolutionPath():
        print(f"{world.name}: RRT found no exact solution in {args.time_limit:g} s (seed {args.seed})")
        return 1
    path = ss.getSolutionPath()
    rrt_length, rrt_states = path.length(), path.getStateCount()
    ptr = PostTriangularRewiring(si)
    ptr.shorten(path)
    print(f"{world.name} (seed {args.seed}): RRT {rrt_length:.1f} {unit}, {rrt_states} states -> "
          f"PTR {path.length():.1f} {unit}, {path.getStateCount()} states "
          f"({100.0 * path.length() / rrt_length:.1f}% of RRT; {ptr.last_stats.passes} passes, "
          f"{ptr.last_stats.checks} motion checks)")
    return 0


def _unit(world):
    """The length unit of a map: metres for a ROS YAML map, pixels (the paper's maps, bare images) otherwise."""
    return "m" if str(world.source).lower().endswith((".yaml", ".yml")) else "px"


def _run_convert(args):
    from pathlib import Path

    from .maps import load_map

    world = load_map(args.map, start=args.start, goal=args.goal)
    out = Path(args.output)
    if out.suffix.lower() != ".json":
        raise ParameterError(f"output {args.output!r} must be a .json file (the map file format)")
    world.to_file(out)
    rings = sum(1 + len(p.interiors) for p in world.obstacles)
    print(f"{world.name}: {len(world.obstacles)} obstacles ({rings} rings), {len(world.pinches)} pinch points, "
          f"bounds {world.bounds} -> {out}")
    return 0


def _point(text):
    """argparse type of one coordinate: a finite number."""
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"coordinate {text!r} must be a finite number")
    return value


def _add_query(parser):
    parser.add_argument("--start", nargs=2, type=_point, metavar=("X", "Y"), default=None,
                        help="start in map coordinates (required for an image map; replaces a JSON map's own)")
    parser.add_argument("--goal", nargs=2, type=_point, metavar=("X", "Y"), default=None,
                        help="goal in map coordinates (required for an image map; replaces a JSON map's own)")


def build_parser():
    """The argument parser of ``ptr-ompl``."""
    parser = _OneLineParser(prog="ptr-ompl", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", parser_class=_OneLineParser)
    demo = sub.add_parser("demo", help="plan once with RRT on a map, apply PTR, print both lengths")
    demo.add_argument("map", nargs="?", default=DEFAULT_DEMO_MAP,
                      help="bundled map name, map file, image or ROS map YAML (default map1)")
    demo.add_argument("--seed", type=int, default=DEFAULT_SEED, help="random seed (default 0; OMPL gets seed + 1, it refuses 0)")
    demo.add_argument("--time-limit", type=_seconds, default=DEFAULT_TIME_LIMIT, help="RRT time limit in s (default 10)")
    _add_query(demo)
    demo.set_defaults(func=_run_demo)
    from . import benchmark

    bench = sub.add_parser("bench", help="run the paper's benchmark on the bundled maps")
    benchmark.add_arguments(bench)
    bench.set_defaults(func=benchmark.run_from_args)
    convert = sub.add_parser("convert", help="write a map (image, ROS YAML or JSON) as a self-contained JSON map")
    convert.add_argument("map", help="bundled map name, map file, image (.pgm .ppm .png) or ROS map YAML")
    convert.add_argument("-o", "--output", required=True, help="the JSON map file to write")
    _add_query(convert)
    convert.set_defaults(func=_run_convert)
    return parser


def main(argv=None):
    """Entry point: parse ``argv``, run the subcommand, turn project errors into exit status 2."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "func", None) is None:
        parser.print_help()
        return EXIT_USAGE
    try:
        return args.func(args)
    except PtrOmplError as exc:
        print(f"ptr-ompl: error: {exc}", file=sys.stderr)
        return EXIT_USAGE


if __name__ == "__main__":
    sys.exit(main())
