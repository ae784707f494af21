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
import json
import statistics
import sys
import tempfile
from pathlib import Path

import numpy as np

from ptr_ompl import cli

REFERENCE = "simplifyMax"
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
    """The bench's JSON result of one world under one planner."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "bench.json"
        status = cli.main(["bench", *args, "--planner", planner, "--trials", str(trials), "--seed", str(seed),
                           "--time-limit", str(time_limit), "--methods", *METHODS, "--jobs", str(jobs),
                           "--json", str(out)])
        if status:
            raise SystemExit(status)
        return json.loads(out.read_text())


def pooled(result: dict) -> dict:
    """The world's figures pooled over its maps, from each solved trial's record."""
    ratios, lengths, calls, times, collide = [], {m: [] for m in METHODS}, {m: [] for m in METHODS}, \
        {m: [] for m in METHODS}, {m: 0 for m in METHODS}
    for entry in result["maps"].values():
        for run in entry["runs"]:
            got = run["methods"]
            if not run.get("solved") or any(got.get(m, {}).get("length") is None for m in METHODS):
                continue
            ratios.append(got["TautDropIn"]["length"] / got[REFERENCE]["length"])
            for m in METHODS:
                lengths[m].append(got[m]["length"])
                calls[m].append(got[m]["validity_calls"] or 0)
                times[m].append(got[m]["time_ms"])
                collide[m] += bool(got[m]["collides_10x"])
    if not ratios:
        return {"solved": 0}
    p95 = float(np.percentile(ratios, 95))        # numpy's linear percentile, as the bench's versus_reference

    def ratio(values, a, b, how):
        below = how(values[b])
        return how(values[a]) / below if below else float("nan")

    return {"solved": len(ratios), "max": max(ratios), "p95": p95, "mean": statistics.fmean(ratios),
            "inverse max": max(1.0 / r for r in ratios),
            "length": ratio(lengths, "TautDropIn", REFERENCE, statistics.fmean),
            "calls": ratio(calls, "TautDropIn", REFERENCE, statistics.median),
            "time": ratio(times, "TautDropIn", REFERENCE, statistics.median),
            "10x": f"{collide['TautDropIn']} / {collide[REFERENCE]}",
            "PTR/rV time": ratio(times, "PTR", "reduceVertices", statistics.median)}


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
