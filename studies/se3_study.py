"""TautDropIn against OMPL's simplifiers in SE(3): a rod through a window, behind OMPL's discrete validator.

``python -m studies.se3_study [--trials-rrt 30] [--trials-rrtconnect 15] [--seed 0] [--markdown FILE]``

The scene is :class:`~ptr_ompl.robots.rigid_body.RodThroughWindow`. Per planner
(stock ``og.RRT`` and ``og.RRTConnect``, OMPL's default range) and trial ``k``,
OMPL is seeded with ``seed + k`` and plans on an ``SE3StateSpace`` whose only
checker is the scene's exact state test, a counted Python callable, behind OMPL's
own ``DiscreteMotionValidator`` at ``--resolution`` (OMPL's default 0.01). Each
method then gets its own copy of the raw path (reseeded per method, as the
bench does: :func:`~ptr_ompl.benchmark.trials.method_seed`): OMPL's
``simplifyMax``, ``reduceVertices`` and ``partialShortcutPath``, and every
registered ptr_ompl post-processor (one that refuses the space, with a
``StateSpaceError``, is reported as refused). Recorded per result: ``path.length()``
(the space's own distance), validity-checker calls, time, the seconds spent
inside the checker, validity under the run's ``si`` (every state, every motion in
the path's direction) and whether it collides at 10x the resolution (a fresh
``si`` at resolution / 10, ``checkMotion`` per segment).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

from ompl import geometric as og
from ompl import util as ou

from ptr_ompl.adapters import CountingValidityChecker, rows_valid, seed_ompl, state_reader, state_writer, states_valid
from ptr_ompl.benchmark.setups import DEFAULT_RESOLUTION, RECHECK_FACTOR, solve
from ptr_ompl.benchmark.trials import method_seed
from ptr_ompl.errors import ParameterError, PtrOmplError, StateSpaceError
from ptr_ompl.robots.rigid_body import RodThroughWindow

from .worlds import space_information

__all__ = ["OMPL_SIMPLIFIERS", "PLANNERS", "format_report", "main", "run_study"]

PLANNERS = ("RRT", "RRTConnect")
OMPL_SIMPLIFIERS = ("simplifyMax", "reduceVertices", "partialShortcutPath")
TIME_LIMIT = 30.0          # seconds a planner may take per trial; a trial without an exact solution is skipped
TARGETS = (("mean length", "length", statistics.fmean), ("median validity calls", "calls", statistics.median),
           ("median time", "seconds", statistics.median))


def _collides_at(fine, rows):
    """True when ``rows`` fail ``fine``'s checks (its first state, then checkMotion per segment)."""
    return not rows_valid(fine, rows)


def _run_method(si, path, method):
    if method in OMPL_SIMPLIFIERS:
        getattr(og.PathSimplifier(si), method)(path)
        return
    from ptr_ompl.postprocessors import POST_PROCESSORS

    POST_PROCESSORS[method](si).shorten(path)


def _plan(scene, planner, trial_seed, resolution, time_limit):
    """``(ss, counter)`` with an exact solution, or ``(None, None)``."""
    seed_ompl(trial_seed)
    ss = og.SimpleSetup(scene.make_space())
    si = ss.getSpaceInformation()
    counter = CountingValidityChecker(si, scene.make_state_test())
    ss.setStateValidityChecker(counter)
    si.setStateValidityCheckingResolution(resolution)
    write = state_writer(si.getStateSpace())
    start, goal = si.allocState(), si.allocState()
    for state, row in zip((start, goal), scene.start_goal()):
        write(state, row)
    ss.setStartAndGoalStates(start, goal)
    algorithm = getattr(og, planner)(si)
    if scene.planner_range is not None:
        algorithm.setRange(scene.planner_range)
    ss.setPlanner(algorithm)
    solve(ss, time_limit)
    if not ss.haveExactSolutionPath():
        return None, None
    return ss, counter


def run_study(*, trials=None, seed=0, resolution=DEFAULT_RESOLUTION, time_limit=TIME_LIMIT, scene=None, report=None):
    """Records per planner: ``{planner: {"failed": n, "methods": {method: [record, ...] or "refused"}}}``.

    ``trials`` maps a planner name to its trial count (default: RRT 30, RRTConnect 15). A record has
    ``length``, ``calls``, ``seconds``, ``checker_seconds``, ``valid`` and ``collides_10x``.
    """
    from ptr_ompl.postprocessors import POST_PROCESSORS

    scene = RodThroughWindow() if scene is None else scene
    trials = {"RRT": 30, "RRTConnect": 15} if trials is None else dict(trials)
    methods = (*OMPL_SIMPLIFIERS, *POST_PROCESSORS)
    fine, _ = space_information(scene.make_space(), scene.make_state_test(), resolution / RECHECK_FACTOR)
    read = state_reader(fine.getStateSpace())
    results = {}
    for planner, count in trials.items():
        out = results[planner] = {"failed": 0, "plan_seconds": [], "methods": {m: [] for m in methods}, "errors": []}
        for k in range(count):
            t0 = time.perf_counter()
            ss, counter = _plan(scene, planner, seed + k, resolution, time_limit)
            out["plan_seconds"].append(time.perf_counter() - t0)
            if ss is None:
                out["failed"] += 1
                continue
            si, raw = ss.getSpaceInformation(), ss.getSolutionPath()
            for method in methods:
                if out["methods"][method] == "refused":
                    continue
                seed_ompl(method_seed(seed + k, method))
                path = og.PathGeometric(raw)
                counter.reset()
                start = time.perf_counter()
                try:
                    _run_method(si, path, method)
                except StateSpaceError:
                    out["methods"][method] = "refused"
                    continue
                except PtrOmplError as error:          # a broken promise: reported, the study goes on
                    out["errors"].append(f"{method}, trial {k}: {error}")
                    continue
                seconds = time.perf_counter() - start
                calls, checker_seconds = counter.calls, counter.seconds
                states = path.getStates()
                rows = [read(s) for s in states]
                valid = states_valid(si, states)
                del states
                out["methods"][method].append({
                    "length": path.length(), "calls": calls, "seconds": seconds, "checker_seconds": checker_seconds,
                    "valid": valid, "collides_10x": _collides_at(fine, rows)})
            if report is not None:
                report(f"# {planner} trial {k} done")
    return results


def _table(out):
    lines = [("| method | mean length | / simplifyMax | median validity calls | median ms | median checker ms "
              "| invalid under si | collides at 10x |"),
             "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    ref = out["methods"]["simplifyMax"]
    ref_mean = statistics.fmean(r["length"] for r in ref) if ref else float("nan")
    for method, records in out["methods"].items():
        if records == "refused":
            lines.append(f"| {method} | refused (StateSpaceError) | | | | | | |")
            continue
        if not records:
            lines.append(f"| {method} | no result | | | | | | |")
            continue
        mean = statistics.fmean(r["length"] for r in records)
        n = len(records)
        lines.append(f"| {method} | {mean:.4f} | {mean / ref_mean:.4f} "
                     f"| {statistics.median(r['calls'] for r in records):,.0f} "
                     f"| {1e3 * statistics.median(r['seconds'] for r in records):.1f} "
                     f"| {1e3 * statistics.median(r['checker_seconds'] for r in records):.1f} "
                     f"| {sum(not r['valid'] for r in records)}/{n} | {sum(r['collides_10x'] for r in records)}/{n} |")
    return lines


def _targets(out, contender="TautDropIn", reference="simplifyMax"):
    a, b = out["methods"].get(contender), out["methods"].get(reference)
    if not isinstance(a, list) or not isinstance(b, list) or not a or not b:
        return [f"{contender} against {reference}: no comparison ({contender}: {a if isinstance(a, str) else 'no result'})"]
    lines = [f"| {contender} / {reference} | {contender} | {reference} | ratio | target |", "| --- | ---: | ---: | ---: | --- |"]
    for label, key, stat in TARGETS:
        x, y = stat(r[key] for r in a), stat(r[key] for r in b)
        scale = 1e3 if key == "seconds" else 1.0
        lines.append(f"| {label}{' (ms)' if key == 'seconds' else ''} | {scale * x:,.4g} | {scale * y:,.4g} "
                     f"| {x / y:.3f} | {'met' if x <= y else 'not met'} |")
    x, y = sum(r["collides_10x"] for r in a), sum(r["collides_10x"] for r in b)
    lines.append(f"| results colliding at 10x | {x}/{len(a)} | {y}/{len(b)} | | {'met' if x <= y else 'not met'} |")
    return lines


def format_report(results, *, seed, resolution, scene=None, wall_seconds=None):
    """Markdown: the set-up, then per planner the methods' table and TautDropIn's four targets."""
    scene = RodThroughWindow() if scene is None else scene
    calls = sum(r["calls"] for out in results.values() for recs in out["methods"].values()
                if isinstance(recs, list) for r in recs)
    inside = sum(r["checker_seconds"] for out in results.values() for recs in out["methods"].values()
                 if isinstance(recs, list) for r in recs)
    lines = [f"{scene.space_name} ({scene.units}); the scene's exact state test (oriented box against boxes) "
             f"behind OMPL's DiscreteMotionValidator at resolution {resolution:g}; planners at "
             f"{'OMPL default range' if scene.planner_range is None else f'range {scene.planner_range:g}'}, "
             f"seed {seed} + trial. Checker: {1e6 * inside / max(calls, 1):.1f} us per call over "
             f"{calls:,} calls (timer included)." + ("" if wall_seconds is None else f" Wall time {wall_seconds:.0f} s.")]
    for planner, out in results.items():
        solved = len(out["plan_seconds"]) - out["failed"]
        lines += ["", (f"### {planner}: {solved} paths ({out['failed']} trials without an exact solution in "
                       f"{TIME_LIMIT:g} s; median planning {statistics.median(out['plan_seconds'] or [0]):.2f} s)"), ""]
        lines += _table(out) + [""] + _targets(out)
        lines += [f"- error: {e}" for e in out["errors"]]
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m studies.se3_study", description=__doc__.splitlines()[0])
    parser.add_argument("--trials-rrt", type=int, default=30)
    parser.add_argument("--trials-rrtconnect", type=int, default=15)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--resolution", type=float, default=DEFAULT_RESOLUTION)
    parser.add_argument("--markdown", default=None, help="also write the report to this file")
    args = parser.parse_args(argv)
    ou.setLogLevel(ou.LogLevel.LOG_WARN)
    try:
        if min(args.trials_rrt, args.trials_rrtconnect) < 0 or not 0 < args.resolution <= 1:
            raise ParameterError(f"trials ({args.trials_rrt}, {args.trials_rrtconnect}) must be >= 0 and "
                               f"resolution {args.resolution!r} in (0, 1]")
        start = time.perf_counter()
        results = run_study(trials={"RRT": args.trials_rrt, "RRTConnect": args.trials_rrtconnect}, seed=args.seed,
                            resolution=args.resolution, report=lambda line: print(line, file=sys.stderr, flush=True))
        text = format_report(results, seed=args.seed, resolution=args.resolution,
                             wall_seconds=time.perf_counter() - start)
    except PtrOmplError as error:
        print(f"se3_study: {error}", file=sys.stderr)
        return 2
    print(text)
    if args.markdown:
        command = " ".join(["python -m studies.se3_study", *(sys.argv[1:] if argv is None else argv)])
        with open(args.markdown, "w", encoding="utf-8") as f:
            f.write(f"# TautDropIn in SE(3): a rod through a window\n\n`{command}`\n\n{text}\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
