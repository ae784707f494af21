#!/usr/bin/env python3
"""A MoveIt planning scene and motion-plan request: stock RRTConnect, then ptr_ompl.simplify_solution(ss).

The MoveIt user's script: a scene file (``world.collision_objects``: boxes,
spheres, cylinders) and a request file (the start joint state and a joint-space
goal) become a pybullet scene (``ptr_ompl.robots.moveit_scene.MoveItScene``);
OMPL plans with stock ``og.RRTConnect`` behind the scene's validity test
(counted: ``ptr_ompl.adapters.CountingValidityChecker``) and OMPL's default
discrete motion validator; ``ptr_ompl.simplify_solution(ss)`` shortens the
solution in place of ``ss.simplifySolution()``. It prints the length before and
after, the validity calls and the time of each step, and whether the path is
valid under the run's checker and at 10x the resolution (a fresh ``si`` with a
tenth of the resolution: a motion can pass the planner's checks and clip an
object between two checked states).

``python examples/moveit_scene.py --scene scene.yaml --request request.yaml
[--urdf robot.urdf] [--srdf robot.srdf]`` (default robot: pybullet_data's
Panda). Without ``--scene``/``--request`` it runs MotionBenchMaker's problem
``box/0001`` from ``shared/outside/mbm-panda/problems.tar.bz2`` beside the
repository, with the sphere model and SRDF shipped there (``--problem`` picks
another). Needs the ``arm`` extra (``pip install 'ptr-ompl[arm]'``).
"""

import argparse
import sys
import time
from pathlib import Path

from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

import ptr_ompl
from ptr_ompl.adapters import CountingValidityChecker, rows_valid

DEFAULT_PROBLEM = "box/0001"
DEFAULT_TIME_LIMIT = 10.0
FINE = 10           # the re-check's resolution is the planner's divided by this
MBM = Path("shared") / "outside" / "mbm-panda"


def shared_mbm():
    """``shared/outside/mbm-panda`` beside the repository (or beside one of its parent folders), or None."""
    for base in Path(__file__).resolve().parent.parent.parents:
        if (base / MBM / "problems.tar.bz2").is_file():
            return base / MBM
    return None


def load(args):
    """The MoveItScene the arguments name, and a line saying where it came from."""
    from ptr_ompl.robots.moveit_scene import MoveItScene
    from ptr_ompl.robots.problem_set import read_problem_set

    options = {"urdf": args.urdf, "srdf": args.srdf}
    if args.scene or args.request:
        if not (args.scene and args.request):
            raise ptr_ompl.ParameterError("--scene and --request go together")
        return MoveItScene(args.scene, args.request, **options), f"{args.scene} + {args.request}"
    folder = shared_mbm()
    if folder is None:
        raise ptr_ompl.ParameterError("no --scene/--request, and no shared/outside/mbm-panda/problems.tar.bz2 beside "
                                      "the repository to take the default problem from")
    family, _, number = args.problem.partition("/")
    if not number.isdigit():
        raise ptr_ompl.ParameterError(f"--problem {args.problem!r} must be FAMILY/NUMBER, e.g. {DEFAULT_PROBLEM}")
    problems = read_problem_set(folder / "problems.tar.bz2", families=[family], count=int(number))
    options = {"urdf": args.urdf or folder / "panda_spherized.urdf", "srdf": args.srdf or folder / "panda.srdf"}
    return MoveItScene.from_problem(problems[-1], **options), f"MotionBenchMaker {problems[-1].name}"


def valid_at(scene, rows, resolution):
    """Whether the path through ``rows`` passes a fresh si at ``resolution`` (its first state, then each motion)."""
    si = ob.SpaceInformation(scene.make_space())
    si.setStateValidityChecker(scene.make_state_test())
    si.setStateValidityCheckingResolution(resolution)
    si.setup()
    return rows_valid(si, rows)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scene", metavar="YAML", help="a MoveIt planning scene")
    parser.add_argument("--request", metavar="YAML", help="a MoveIt motion-plan request")
    parser.add_argument("--urdf", metavar="PATH", help="the robot (default: pybullet_data's Panda; for the default "
                                                       "problem, shared/'s sphere model)")
    parser.add_argument("--srdf", metavar="PATH", help="MoveIt's SRDF: its disable_collisions pairs and groups")
    parser.add_argument("--problem", default=DEFAULT_PROBLEM, metavar="FAMILY/NUMBER",
                        help=f"the MotionBenchMaker problem without --scene/--request (default {DEFAULT_PROBLEM})")
    parser.add_argument("--seed", type=int, default=0, help="OMPL's seed (default 0)")
    parser.add_argument("--time-limit", type=float, default=DEFAULT_TIME_LIMIT,
                        help=f"RRTConnect's time limit in seconds (default {DEFAULT_TIME_LIMIT:g})")
    args = parser.parse_args(argv)
    ou.setLogLevel(ou.LogLevel.LOG_WARN)
    try:
        ptr_ompl.seed_ompl(args.seed)
        scene, source = load(args)
        with scene:
            ss = og.SimpleSetup(scene.make_space())
            si = ss.getSpaceInformation()
            checker = CountingValidityChecker(si, scene.make_state_test())
            ss.setStateValidityChecker(checker)
            si.setStateValidityCheckingResolution(scene.resolution)
            start, goal = si.allocState(), si.allocState()
            for i, (a, b) in enumerate(zip(*scene.start_goal())):
                start[i], goal[i] = a, b
            ss.setStartAndGoalStates(start, goal)
            ss.setPlanner(og.RRTConnect(si))
            t0 = time.perf_counter()
            ss.solve(args.time_limit)
            planning = time.perf_counter() - t0
            print(f"{source}: {scene.urdf.name}" + (f" with {Path(scene.srdf.source).name}" if scene.srdf else "")
                  + f", {scene.space_name}, resolution {scene.resolution:g}, seed {args.seed}")
            for note in scene.notes:
                print(f"note: {note}")
            if not ss.haveExactSolutionPath():
                print(f"RRTConnect found no exact solution in {args.time_limit:g} s")
                return 1
            raw = ptr_ompl.path_to_array(ss.getSolutionPath(), len(scene.joints))
            print(f"RRTConnect: {planning:.3f} s, {checker.calls} validity calls")
            checker.reset()
            t0 = time.perf_counter()
            result = ptr_ompl.simplify_solution(ss)
            seconds = time.perf_counter() - t0
            rows = ptr_ompl.path_to_array(ss.getSolutionPath(), len(scene.joints))
            print(f"simplify_solution: {result.method}")
            print(f"length before: {result.length_before:.4f} rad, after: {result.length_after:.4f} rad")
            print(f"validity calls: {checker.calls}, time: {seconds * 1e3:.1f} ms")
            print(f"valid under the run's checker: before {valid_at(scene, raw, scene.resolution)}, "
                  f"after {valid_at(scene, rows, scene.resolution)}")
            print(f"valid at {FINE}x the resolution: before {valid_at(scene, raw, scene.resolution / FINE)}, "
                  f"after {valid_at(scene, rows, scene.resolution / FINE)}")
    except ptr_ompl.PtrOmplError as exc:
        print(f"{parser.prog}: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
