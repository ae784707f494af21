"""Check the bundled maps against the paper's RRT column (a small tool; the benchmark supersedes it).

The paper's maps are not published, so ``maps/map1.json`` .. ``map4.json`` are
reconstructions; they were tuned until stock OMPL ``og.RRT`` (range = the
map's step, default goal bias) on :meth:`PolygonMap.simple_setup`, stopped at
its first exact solution, gives a mean first-path length close to the paper's
RRT column. Only that column is a calibration target; the post-processed
column is what the benchmark measures and must not be tuned toward.

Run ``python -m studies.calibration [--maps ...] [--trials N] [--seed S]``.

Seeding: trial ``k`` of a run with seed ``S`` uses seed ``S + k``, set with
:func:`~ptr_ompl.adapters.seed_ompl` (OMPL seed ``S + k + 1``, since
OMPL refuses 0) right before the trial's SimpleSetup and planner are
created. All trials run in one process; each is still reproducible on its
own, whatever ran before it.
"""

from __future__ import annotations

import argparse
import math
import numbers
from typing import NamedTuple

import numpy as np

from ptr_ompl.errors import ParameterError, PtrOmplError
from ptr_ompl.adapters import seed_ompl
from ptr_ompl.maps import bundled_map_names, load_map

__all__ = [
    "PAPER_RRT_LENGTH",
    "RrtTrial",
    "MapCalibration",
    "rrt_first_path",
    "calibrate_map",
    "format_table",
    "main",
]

# Table 2-5 of the paper, RRT column: mean first-path length (px) over 100 trials.
PAPER_RRT_LENGTH = {"map1": 1932.0, "map2": 969.0, "map3": 591.0, "map4": 1533.0}
TOLERANCE = 0.15                # accepted relative deviation of the mean length from the paper
DEFAULT_TRIALS = 100
DEFAULT_SEED = 0
DEFAULT_TIME_LIMIT = 10.0       # seconds; generous, so a failure means "no exact path", not "too slow"


class RrtTrial(NamedTuple):
    """One RRT run: first exact path length (NaN when none), planning time in seconds, exact or not."""

    length: float
    time: float
    exact: bool


class MapCalibration(NamedTuple):
    """All trials of one map and the paper's RRT length for it (None when the map is not the paper's)."""

    name: str
    lengths: np.ndarray
    times: np.ndarray
    failures: int
    target: float | None

    @property
    def deviation(self):
        """Relative deviation of the mean length from the paper's value (NaN without a target)."""
        if self.target is None or not np.isfinite(self.lengths).any():
            return math.nan
        return float(np.nanmean(self.lengths)) / self.target - 1.0


def _check_count(value, what, minimum):
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < minimum:
        raise ParameterError(f"{what} {value!r} must be an integer >= {minimum}")
    return int(value)


def rrt_first_path(world, seed, *, time_limit=DEFAULT_TIME_LIMIT):
    """Run stock ``og.RRT`` once on ``world`` until its first exact solution.

    Parameters
    ----------
    world : PolygonMap
        The map; RRT's range is ``world.step``, the goal bias OMPL's default.
    seed : int
        Trial seed (>= 0), see :func:`~ptr_ompl.adapters.seed_ompl`.
    time_limit : float, keyword-only
        Seconds RRT may run; an approximate solution counts as a failure.

    Returns
    -------
    RrtTrial
    """
    from ompl import geometric as og

    if not (isinstance(time_limit, numbers.Real) and math.isfinite(time_limit) and time_limit > 0):
        raise ParameterError(f"time_limit {time_limit!r} must be a positive number of seconds")
    seed_ompl(seed)
    ss = world.simple_setup()
    planner = og.RRT(ss.getSpaceInformation())
    planner.setRange(world.step)
    ss.setPlanner(planner)
    ss.solve(float(time_limit))
    exact = ss.haveExactSolutionPath()
    length = ss.getSolutionPath().length() if exact else math.nan
    return RrtTrial(float(length), float(ss.getLastPlanComputationTime()), bool(exact))


def calibrate_map(world, *, trials=DEFAULT_TRIALS, seed=DEFAULT_SEED, time_limit=DEFAULT_TIME_LIMIT):
    """Run ``trials`` RRT trials with seeds ``seed .. seed + trials - 1`` and collect the results."""
    trials = _check_count(trials, "trials", 1)
    seed = _check_count(seed, "seed", 0)
    runs = [rrt_first_path(world, seed + k, time_limit=time_limit) for k in range(trials)]
    return MapCalibration(
        name=world.name or "map",
        lengths=np.array([r.length for r in runs]),
        times=np.array([r.time for r in runs]),
        failures=sum(not r.exact for r in runs),
        target=PAPER_RRT_LENGTH.get(world.name),
    )


def format_table(results):
    """A Markdown table of :class:`MapCalibration` results (lengths in px, times in ms)."""
    rows = ["| map | mean length | std | median | paper RRT | deviation | median time (ms) "
            "| max time (ms) | failures |",
            "|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in results:
        solved = r.lengths[np.isfinite(r.lengths)]
        stats = (f"{solved.mean():.0f} | {solved.std():.0f} | {np.median(solved):.0f}" if solved.size
                 else "- | - | -")
        target = f"{r.target:.0f}" if r.target is not None else "-"
        deviation = f"{100 * r.deviation:+.1f}%" if math.isfinite(r.deviation) else "-"
        rows.append(f"| {r.name} | {stats} | {target} | {deviation} | {1000 * np.median(r.times):.0f} "
                    f"| {1000 * r.times.max():.0f} | {r.failures}/{len(r.lengths)} |")
    return "\n".join(rows)


def main(argv=None):
    """Command line: print the calibration table.

    Exit status 1 when a map's mean length is outside the tolerance or a
    trial found no exact path; 2 on bad input.
    """
    names = bundled_map_names()
    parser = argparse.ArgumentParser(prog="python -m studies.calibration",
                                     description="RRT first-path lengths on the bundled maps vs the paper.")
    parser.add_argument("--maps", nargs="+", choices=names, default=names)
    parser.add_argument("--trials", type=int, default=DEFAULT_TRIALS)
    parser.add_argument("--seed", type=int, default=DEFAULT_SEED)
    parser.add_argument("--time-limit", type=float, default=DEFAULT_TIME_LIMIT, help="seconds per trial")
    args = parser.parse_args(argv)
    try:
        results = []
        for name in args.maps:
            results.append(calibrate_map(load_map(name), trials=args.trials, seed=args.seed,
                                         time_limit=args.time_limit))
            print(f"{name}: done", flush=True)
    except PtrOmplError as exc:
        parser.exit(2, f"error: {exc}\n")
    print(f"\nRRT (range = map step, default goal bias), {args.trials} trials, seeds "
          f"{args.seed}..{args.seed + args.trials - 1}, first exact solution, time limit {args.time_limit:g} s\n")
    print(format_table(results))
    missed = [r.name for r in results if r.target is not None
              and not (math.isfinite(r.deviation) and abs(r.deviation) <= TOLERANCE)]
    failed = [r.name for r in results if r.failures]
    if missed:
        print(f"\noutside +-{100 * TOLERANCE:.0f}% of the paper: {', '.join(missed)}")
    if failed:
        print(f"\ntrials without an exact path: {', '.join(failed)}")
    return 1 if missed or failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
