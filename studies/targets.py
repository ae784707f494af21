"""Issue 23's targets across the bench's worlds: TautDropIn against simplifyMax, PTR against reduceVertices.

``python -m studies.targets [--trials N] [--seed S] [--worlds NAME ...] [--planners RRT RRTConnect]
[--jobs J] [--markdown FILE]`` runs ``ptr-ompl bench`` once per world and planner (``--methods TautDropIn
simplifyMax PTR reduceVertices``; the times of one run compare), and prints, pooled
over the world's maps, from every solved trial:

* TautDropIn's per-trial length ratio to simplifyMax on the same raw path: mean, 95th percentile and
  maximum (the target: at most 1.05 in every trial), as the bench's ``versus_simplifyMax`` figures
  (:func:`ptr_ompl.benchmark.report.versus_reference`) give them for one map, pooled over the maps;
* the same ratio the other way round, simplifyMax's length over TautDropIn's: its maximum (where the
  two take different routes, each has trials the other wins by far);
* the ratios of the mean length, the median validity calls and the median time (targets: <= 1);
* the results that collide at 10x the resolution, TautDropIn's against simplifyMax's (target: no more);
* PTR's median time over reduceVertices' (issue 23's target on the paper's maps: <= 1).

A world is a set of bench arguments (:data:`WORLDS`); the figures are as a run measures them, times on
the machine as loaded. The page ``docs/results-targets.md`` is this command's ``--markdown`` output.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
from pathlib import Path

from ptr_ompl import cli
from ptr_ompl.benchmark.report import REFERENCE, per_trial_ratios, versus_reference
from ptr_ompl.benchmark.run import read_json

METHODS = ["TautDropIn", REFERENCE, "PTR", "reduceVertices"]

# name -> the bench's arguments (maps, robot, checker); the list: R^2 discrete and raster, box,
# Dubins, Reeds-Shepp, arm 7 and 10, rod, Panda, the kinematic chain, the doors
WORLDS = {
    "R^2 exact (paper maps)": [],
    "R^2 discrete": ["--checker", "discrete"],
    "R^2 raster": ["--checker", "raster", "--maps", "maze", "floorplan"],
    "box 20 10": ["--robot", "box", "20", "10"],
    "box 6 2 doors": ["--robot", "box", "6", "2", "--maps", "doors"],
    "Dubins 20": ["--robot", "car", "dubins", "20", "--maps", "map1", "map2"],
    "Reeds-Shepp 20": ["--robot", "car", "reeds", "20", "--maps", "map1", "map2"],
    "arm 7": ["--robot", "arm", "7", "--maps", "map1", "workcell"],
    "arm 10": ["--robot", "arm", "10", "--maps", "map1", "workcell"],
    "chain 10": ["--robot", "chain", "10"],
    "rod SE(3)": ["--robot", "rod"],
    "Panda": ["--robot", "panda"],
    "Panda divider": ["--robot", "panda", "query=divider"],
}

COLUMNS = ("world", "planner", "solved", "max", "p95", "mean", "inverse max", "length", "calls", "time", "10x",
           "PTR/rV time")


def run_world(args: list[str], planner: str, trials: int, seed: int, time_limit: float, jobs: int = 1) -> dict:
    """The bench's result of one world under one planner, its trials as TrialRecords (``read_json``)."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "bench.json"
        status = cli.main(["bench", *args, "--planner", planner, "--trials", str(trials), "--seed", str(seed),
                           "--time-limit", str(time_limit), "--methods", *METHODS, "--jobs", str(jobs),
                           "--json", str(out)])
        if status:
            raise SystemExit(status)
        return read_json(out)


def pooled(result: dict) -> dict:
    """The world's figures pooled over its maps, from each solved trial where every method made a path.

    The per-trial figures are the bench's own (:func:`~ptr_ompl.benchmark.report.versus_reference` and
    :func:`~ptr_ompl.benchmark.report.per_trial_ratios`, given the pooled trials).
    """
    solved = [run for entry in result["maps"].values() for run in entry["runs"]
              if run.solved and all(run.path_record(m) is not None for m in METHODS)]
    versus = versus_reference(solved, "TautDropIn")
    if versus is None:
        return {"solved": 0}
    records = {m: [run.path_record(m) for run in solved] for m in METHODS}

    def ratio(key, a, b, how):
        below = how([getattr(r, key) or 0 for r in records[b]])
        return how([getattr(r, key) or 0 for r in records[a]]) / below if below else float("nan")

    collide = {m: sum(bool(r.collides_10x) for r in records[m]) for m in METHODS}
    return {"solved": versus["trials"], "max": versus["length_ratio_max"], "p95": versus["length_ratio_p95"],
            "mean": versus["length_ratio_mean"],
            "inverse max": max(1.0 / r for _, r in per_trial_ratios(solved, "TautDropIn", "length")),
            "length": ratio("length", "TautDropIn", REFERENCE, statistics.fmean),
            "calls": ratio("validity_calls", "TautDropIn", REFERENCE, statistics.median),
            "time": ratio("time_ms", "TautDropIn", REFERENCE, statistics.median),
            "10x": f"{collide['TautDropIn']} / {collide[REFERENCE]}",
            "PTR/rV time": ratio("time_ms", "PTR", "reduceVertices", statistics.median)}


def row(world: str, planner: str, figures: dict) -> list[str]:
    def cell(key):
        value = figures.get(key, "")
        return f"{value:.3f}" if isinstance(value, float) else str(value)
    return [world, planner] + [cell(key) for key in COLUMNS[2:]]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=10)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--time-limit", type=float, default=10.0)
    parser.add_argument("--worlds", nargs="*", default=list(WORLDS), choices=list(WORLDS), metavar="WORLD")
    parser.add_argument("--planners", nargs="*", default=["RRT", "RRTConnect"])
    parser.add_argument("--jobs", type=int, default=1, help="the bench's --jobs (default 1)")
    parser.add_argument("--markdown", type=Path)
    args = parser.parse_args(argv)
    rows = []
    for world in args.worlds:
        for planner in args.planners:
            figures = pooled(run_world(WORLDS[world], planner, args.trials, args.seed, args.time_limit, args.jobs))
            rows.append(row(world, planner, figures))
            print(" | ".join(rows[-1]), file=sys.stderr, flush=True)
    table = ["| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    table += ["| " + " | ".join(r) + " |" for r in rows]
    print("\n".join(table))
    if args.markdown:
        command = "python -m studies.targets " + " ".join(argv if argv is not None else sys.argv[1:])
        args.markdown.write_text(PAGE.format(command=command, table="\n".join(table)), encoding="utf-8")
    return 0


PAGE = """# Issue 23's targets across the bench's worlds

Generated by

```
{command}
```

Each row is one `ptr-ompl bench` run (`--methods TautDropIn simplifyMax PTR reduceVertices`,
the world's arguments in `studies/targets.py`), pooled over the world's maps, from the trials the
planner solved. `max`, `p95`, `mean`: TautDropIn's length over simplifyMax's on the same raw path, per
trial (target: `max` at most 1.05); `inverse max`: the largest per-trial ratio the other way round,
simplifyMax's length over TautDropIn's. `length`: the ratio of the mean lengths; `calls`: of the median
validity calls; `time`: of the median times (targets: at most 1). `10x`: results colliding at 10x the
resolution, TautDropIn / simplifyMax (target: no more). `PTR/rV time`: PTR's median time over
reduceVertices' (the target on the paper's maps: at most 1). Times are measured in one run on a shared
machine; lengths and counts are reproducible from the seed, except where a planner is stopped by its time
limit. On the exact polygon checker (`R^2 exact`) simplifyMax calls the exact motion validator, which
makes few validity calls, while TautDropIn walks OMPL's grid of states through the polygon checker:
that is not the case it is built for (`simplify_solution` picks `VertexPulling` there), and its calls
and time in that row compare unlike things.

{table}
"""


if __name__ == "__main__":
    sys.exit(main())
