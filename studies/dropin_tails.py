"""TautDropIn's worst trials against simplifyMax, and two leads of issue 23 measured as variants.

``python -m studies.dropin_tails [--variants NAME ...] -- BENCH-ARGS ...`` runs ``ptr-ompl bench
BENCH-ARGS --methods TautDropIn VARIANTS simplifyMax --jobs 1`` in this process (the variants are
registered here, never in the package) and prints, over every solved trial of every map, each method's
per-trial length ratio to simplifyMax on the same raw path (mean, 95th percentile, maximum, the worst
trials) and its median per-trial ratio of validity calls, plus the results colliding at 10x. Variants:

* ``round2``: a second run of TautDropIn over its own result when the first gained more than
  ``ROUND2_GAIN`` of the length (a second round of steps 2-4 over the cut path; its walker starts
  with an empty cache, so its calls are an upper bound of an in-place second round);
* ``round2-inplace``: the same second round inside the one call, just before the final gate (steps 2-4
  over the cut path, the cache warm; the jumps' path becomes the gate's fallback);
* ``r2:KEY=VALUE,...``: a second round of steps 2-4 in place, gated and bounded (:func:`gated_variant`:
  ``gain`` of step 3 over the jumps, ``last`` sweep's gain, ``jgain`` of the second jumps, ``accept``,
  ``share`` of the first round's calls, ``dense`` and ``bis`` of the second jumps); it prints what each
  call's first round left and what the second did;
* ``partial``: OMPL's ``partialShortcutPath`` after TautDropIn (shortcuts that move one coordinate
  between two points of the path, V. Hartmann et al. 2023 found them to pay most in joint spaces);
* ``then-simplifyMax`` (diagnosis): simplifyMax over TautDropIn's result;
* ``both-ways`` (diagnosis): TautDropIn over the path and over the reversed path, the shorter;
* ``jumps-both-ways``: step 2 from both ends (symmetric spaces), the shorter jump path cut;
* ``FIELD=VALUE,...``: the METRIC schedule with those fields changed (``standoff=1.0``);
* ``steps``: TautDropIn unchanged, with the length after each step recorded (the jumps, the cuts
  and long shortcuts), printed for the worst trials: which step left the length on the table.

Example: ``python -m studies.dropin_tails --variants round2 partial -- --robot panda --planner
RRTConnect --trials 15 --seed 0``.

What it found (2026-12-25, 2-core machine, variants ``steps round2 partial then-simplifyMax``):

* ``-- --robot chain 10 --trials 10 --seed 0 --time-limit 10`` (RRT; 6 of 10 solved): TautDropIn's
  per-trial ratio mean 1.007, p95 1.148, max 1.194 (trial 0: 48.65 rad against simplifyMax's 40.7) at
  0.68x its calls. The tail is step 2's: trial 0's jumps left 63.9 of the input's 87.4 rad (the others
  42-49), and the cuts, local by design, took it to 48.65; the long shortcuts (>= 5% between vertices)
  found nothing. A second round over the cut path (``round2``) removes it: mean 0.937, max 1.000, at
  0.98x simplifyMax's calls (an upper bound: its walker starts with an empty cache) and 1.69x its time;
  ``partial`` gives max 1.132 at 0.73x; simplifyMax after TautDropIn max 1.107 at 1.50x.
* ``-- --robot panda query=divider --planner RRTConnect --trials 15 --seed 0``: mean 0.923, p95 1.015,
  max 1.049 (trial 10: input 14.26, jumps 9.02, cuts 6.34 rad) at 0.77x the calls; 10x collisions 1
  against simplifyMax's 4. ``round2`` mean 0.918, max 1.039 at 1.09x the calls (10x: 3); ``partial`` max
  1.047 at 0.83x; simplifyMax after TautDropIn max 1.049: trial 10's result is a local minimum that
  simplifyMax's own shortcuts cannot leave either, reached through other jumps than simplifyMax's route.
* So the tails come from step 2 (the jumps commit to a route early), not from the cuts or the gate; of the
  leads, only a second round pays on the chain, and it costs calls on the arm. Cut lengths by
  ``si.distance`` in spaces without a metric were not measured here.
* ``round2-inplace`` (the second round inside the call, the cache warm), seed 0, against TautDropIn
  alone, each a per-trial ratio to simplifyMax (mean, max; median calls; results colliding at 10x against
  simplifyMax's): chain 10 RRT (``--time-limit 10``, 7 solved) 0.929, 1.000, 0.92x, 7 of 7 against
  0.993, 1.194, 0.76x, 5 (simplifyMax 4); panda divider RRTConnect 15 trials 0.918, 1.039, 1.06x, 3
  against 0.923, 1.049, 0.77x, 1 (simplifyMax 4); ``--robot arm 7 --maps workcell --trials 10`` 0.979,
  1.000, 0.40x against 0.979, 1.000, 0.33x, 0 collide; ``--robot box 6 2 --maps doors --trials 10``
  0.988, 1.000, 0.94x, 7 against 0.999, 1.015, 0.68x, 3 (simplifyMax 4). It removes the chain's tail,
  but it costs more calls than simplifyMax on the arm's divider query and clips more often than
  simplifyMax on the doors: not taken into TautDropIn.
* ``both-ways`` (diagnosis: TautDropIn over the path and over the reversed path, the shorter) confirms
  where the tails come from: chain 10 RRT (8 solved) max 1.194 -> 1.012, mean 0.985 -> 0.937; panda
  divider max 1.049 -> 1.000, mean 0.923 -> 0.905; at 1.40x and 1.57x simplifyMax's calls. The greedy
  jumps from the start commit to a worse route that the jumps from the goal do not take.
* ``jumps-both-ways``, the cheaper form (step 2 from both ends, only the shorter jump path cut), seed 0:
  panda divider mean 0.910, max 1.000 at 0.97x simplifyMax's calls, 10x 1 (TautDropIn 0.923, 1.049,
  0.77x, 1); but chain 10 RRT (8 solved) mean 1.009, max 1.194 at 0.83x (trial 0 unchanged, trial 7
  1.054): the shorter jump path is not the one that cuts shorter there. Box 6 2 doors 10 trials 0.998,
  max 1.021 at 0.83x, 10x 4 (TautDropIn 0.999, 1.015, 0.68x, 3; simplifyMax 4). Not taken either.
* The gated second rounds (``r2:...``), seed 0, per-trial ratio max, mean, median calls, 10x (simplifyMax's):
  every round run (``r2:gain=0``): chain 1.000, 0.934, 0.88x, 10 (5); panda 1.039, 0.917, 1.06x, 4 (4);
  doors 1.000, 0.988, 0.94x, 7 (4). Its jumps without bisection (``bis=0``): chain 1.001 at 0.79x, panda
  1.042 at 0.98x, doors 1.000 at 0.84x but 10x 5. Kept only where it gains 5% (``accept=0.05``): chain
  1.012 at 0.87x, 10x 6 (TautDropIn 6); panda unchanged at 0.99x (the calls are spent anyway); doors
  unchanged at 0.84x. Gated on step 3's gain over the jumps (``gain=0.2``): fires on most Panda trials
  (gains 12-30%), 1.02x. Gated on the second jumps' gain (``jgain=0.03``): never fires on the chain's
  trial 0, whose second jumps gain 0.7% and whose second cuts then gain 28%. Bounded to half the first
  round's calls (``share=0.5``): trial 0 only to 1.114. Gated on the last corner sweep's gain
  (``last=0.005``: the cuts had not converged): chain 1.012, 0.942, 0.74x, 7 (TautDropIn 7, simplifyMax
  5); panda unchanged at 0.78x (fires on 1 of 15); doors 1.004, 0.994, 0.72x, 4 (4); arm 7 workcell,
  ``--checker discrete`` paper maps and Dubins map1-2 unchanged. Kept only where the round saves 5%
  (``last=0.005,accept=0.05``; it fired on 59 of the 120 box detours of tests/test_dropin.py's standoff
  test, and kept every round, 42 results clipped against 13): chain 1.012, 0.943, 0.78x, 10x 6 (8 solved;
  TautDropIn 1.194, 0.985, 0.69x, 6; simplifyMax 4); panda and doors lengths unchanged at 0.78x and 0.72x
  (0.77x, 0.68x). Not taken into TautDropIn: on the doors, where a round fires on 3 of 10 paths and is
  never kept, the median time ratio went to 1.09x and 1.01x simplifyMax's in two serial runs, against 0.91x
  and 0.88x with one round. Its first sweep does not tell a round worth keeping from the rest (it saved
  1.46% on the chain's trial 0 and 1.27-1.78% on the doors), so stopping a round early lost the chain's fix.
  More corner sweeps instead (``max_sweeps=10``, ``20``): chain trial 0 1.172; doors max 1.015 -> 1.004.
* The tails left after the gated second round (``--variants jumps-both-ways both-ways -- ARGS --trials 10
  --seed 0``; per-trial max, median calls ratio, TautDropIn / jumps-both-ways / both-ways): ``--checker
  discrete --planner RRTConnect`` 1.192 / 1.130 / 1.192 at 0.48x / 0.60x / 0.96x (map3 trial 7: not the
  jumps' direction); ``--checker raster --maps maze floorplan --planner RRTConnect`` 1.368 / 1.324 / 1.331
  at 0.58x / 0.80x / 1.13x (the floor plan's rooms: another route, not the direction); ``--robot panda
  --planner RRTConnect`` 1.116 / 1.030 / 0.994 at 0.78x / 1.03x / 1.57x; ``--robot panda query=divider``
  (RRT) 1.326 / 1.052 / 0.981 at 0.75x / 1.04x / 1.62x. On the Panda the direction is the tail, and
  jumps from both ends remove most of it for about simplifyMax's calls; on the plane it is not.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import statistics
import sys
import tempfile
from pathlib import Path

import numpy as np
from ompl import geometric as og

from ptr_ompl import cli
from ptr_ompl.algorithms.budget import Exhausted
from ptr_ompl.algorithms.taut_dropin import shortcutter
from ptr_ompl.algorithms.taut_dropin.path import Segment, SegmentPath, path_length
from ptr_ompl.postprocessors import TautDropIn, dropin, register_post_processor

ROUND2_GAIN = 0.1          # a second round only where the first shortened the path by more than this share
REFERENCE = "simplifyMax"

STEP_LENGTHS: list[dict] = []          # per TautDropIn call of the 'steps' variant: the length after each step
ROUND_LOG: dict[str, list] = {}        # per gated variant (r2:...), per call: what the first round left, what the second did


def _length(si, states):
    return sum(si.distance(a, b) for a, b in zip(states[:-1], states[1:]))


class _Round2(TautDropIn):
    name = "TautDropIn+round2"

    def shorten_states(self, core, states):
        out = super().shorten_states(core, states)
        before, after = _length(self.si, states), _length(self.si, out)
        if before - after > ROUND2_GAIN * before and len(out) > 2:
            again = super().shorten_states(core, out)
            if _length(self.si, again) < after:
                return again
        return out


def _then_ompl(si, out, simplify):
    """``simplify(path)`` (an ``og.PathSimplifier`` method) over the states ``out``; ``out`` unless it got shorter."""
    path = og.PathGeometric(si, list(out))
    simplify(og.PathSimplifier(si), path)
    n = path.getStateCount()
    if path.length() >= _length(si, out) or n < 2:
        return out
    middle = [si.cloneState(path.getState(i)) for i in range(1, n - 1)]
    del path
    return [out[0], *middle, out[-1]]


class _Partial(TautDropIn):
    name = "TautDropIn+partial"

    def shorten_states(self, core, states):
        return _then_ompl(self.si, super().shorten_states(core, states), og.PathSimplifier.partialShortcutPath)


class _ThenSimplifyMax(TautDropIn):
    """Diagnosis only: simplifyMax over TautDropIn's result (what the random shortcuts still find)."""

    name = "TautDropIn+simplifyMax"

    def shorten_states(self, core, states):
        return _then_ompl(self.si, super().shorten_states(core, states), og.PathSimplifier.simplifyMax)


class _BothWays(TautDropIn):
    """Diagnosis: TautDropIn forwards and over the reversed path (its greedy jumps from the goal), the shorter."""

    name = "TautDropIn+both-ways"

    def shorten_states(self, core, states):
        out = super().shorten_states(core, states)
        if not self.traits.symmetric_distance:
            return out
        back = super().shorten_states(core, states[::-1])[::-1]
        return back if _length(self.si, back) < _length(self.si, out) else out


class _Steps(TautDropIn):
    name = "TautDropIn+steps"

    def shorten_states(self, core, states):
        si = self.si
        record = {"input": _length(si, states)}
        original = shortcutter.Shortcutter.final_gate

        def gate(runner, base):
            record["jumps"] = base.length(si.distance)
            record["cuts"] = runner.path.length(si.distance)
            return original(runner, base)

        shortcutter.Shortcutter.final_gate = gate
        try:
            out = super().shorten_states(core, states)
        finally:
            shortcutter.Shortcutter.final_gate = original
        record["out"] = _length(si, out)
        STEP_LENGTHS.append(record)
        return out


def _second_round(runner, base):
    """Steps 2-4 again, in place, over ``runner``'s cut path where the first round gained more than ``ROUND2_GAIN``.

    The jumps over the cut path's grid states are tested motions, so their path is the gate's new fallback;
    the walker's cache is warm. Returns the fallback for the final gate (``base`` where nothing changed).
    """
    distance = runner.distance
    start, current = path_length(runner.points, distance), runner.path.length(distance)
    if start - current <= ROUND2_GAIN * start or len(runner.path) < 3:
        return base
    try:
        again = runner._jump_round(runner.path, runner.schedule.dense)
    except ValueError:                   # a piece of the cut path failed its own walk: the first round stands
        return base
    length = again.length(distance)
    if length >= current:
        return base
    runner.path = again
    fallback = again.copy()
    runner.cuts(length)
    return fallback


class _Round2InPlace(TautDropIn):
    """A second round inside the one call: :func:`_second_round` just before the final gate."""

    name = "TautDropIn+round2-inplace"

    def shorten_states(self, core, states):
        original = shortcutter.Shortcutter.final_gate

        def gate(runner, base):
            try:
                base = _second_round(runner, base)
            except Exhausted:
                runner.stats.stopped = runner.walker.budget.stopped
            return original(runner, base)

        shortcutter.Shortcutter.final_gate = gate
        try:
            return super().shorten_states(core, states)
        finally:
            shortcutter.Shortcutter.final_gate = original


def _gated_round(runner, base, gain, share=0.0, accept=0.0, dense=None, bisections=None, log=None, jgain=0.0, last=-1.0):
    """A second round of steps 2-4, in place, only where step 3 gained more than ``gain`` of the jumps' length.

    The corner cuts gaining much says the jumps' route was far from taut, so a second pass of jumps over the cut
    path may cross what the first could not. Its validity calls are bounded by ``share`` times the first
    round's (0: unbounded; when the bound runs out the path so far stands, every motion of it tested). Its
    result is kept only if it is shorter than the first round's by more than ``accept`` of the length (else
    the first round's path stands: fewer new tight motions). ``dense`` and ``bisections`` (None: the
    schedule's) are the second round's jumps' ``dense`` and ``jump_bisections``. Returns the gate's fallback.
    """
    from ptr_ompl.algorithms.budget import Budget
    distance = runner.distance
    jumps, current = base.length(distance), runner.path.length(distance)
    record = {"input": path_length(runner.points, distance), "jumps": jumps, "cuts": current,
              "n_in": len(runner.points), "n_jumps": len(base.states), "n_cuts": len(runner.path.states),
              "calls1": runner.stats.validity_calls, "sweeps": runner.counts.sweeps,
              "last": (runner.__dict__.get("sweep_gains") or [0.0])[-1]}
    if record["last"] <= last:
        gain = 2.0                       # the cuts converged: no second round
    if log is not None:
        log.append(record)
    if jumps - current <= gain * jumps or len(runner.path) < 3:
        return base
    walker, outer, schedule = runner.walker, runner.walker.budget, runner.schedule
    first = runner.path.copy()
    if share:
        cap = max(1, int(share * runner.stats.validity_calls))
        if outer.max_count is not None:
            cap = min(cap, max(0, outer.max_count - outer.used))
        walker.budget = Budget(cap, unit="max_calls")
    if bisections is not None:
        runner.schedule = dataclasses.replace(schedule, jump_bisections=bisections)
    before = runner.stats.validity_calls
    fallback = base
    try:
        try:
            again = runner._jump_round(runner.path, schedule.dense if dense is None else dense)
        except ValueError:               # a piece of the cut path failed its own walk: the first round stands
            return base
        runner.schedule = schedule
        record["calls2_jumps"] = runner.stats.validity_calls - before
        length = again.length(distance)
        record["jumps2"] = length
        if length >= (1.0 - jgain) * current:
            return base                  # the second jumps found no new route: no second cuts
        runner.path = again
        fallback = again.copy()
        runner.cuts(length)
    except Exhausted:
        pass
    finally:
        runner.schedule = schedule
        if walker.budget is not outer:
            walker.budget = outer
            outer.used += runner.stats.validity_calls - before
        record["calls2"] = runner.stats.validity_calls - before
        record["round2"] = runner.path.length(distance)
    if fallback is not base and runner.path.length(distance) > (1.0 - accept) * current:
        runner.path = first              # the second round gained too little: the first round's path stands
        return base
    return fallback


def gated_variant(text):
    """``r2:KEY=VALUE,...`` (keys gain, share, accept, dense, bis, jgain): TautDropIn with :func:`_gated_round`.

    ``jgain``: the second round's jumps must be shorter than the first round's cut path by more than this share
    of it, else the second round stops there (no second cuts) and the first round's path stands."""
    opts = dict(item.split("=") for item in text[3:].split(",") if item)
    gain, share, accept, jgain = (float(opts.get(k, d)) for k, d in (("gain", 0.2), ("share", 0), ("accept", 0),
                                                                     ("jgain", 0)))
    last = float(opts.get("last", -1.0))
    dense = int(opts["dense"]) if "dense" in opts else None
    bisections = int(opts["bis"]) if "bis" in opts else None

    class _Gated(TautDropIn):
        name = f"TautDropIn+{text}"

        def shorten_states(self, core, states):
            original = shortcutter.Shortcutter.final_gate

            def gate(runner, base):
                try:
                    base = _gated_round(runner, base, gain, share, accept, dense, bisections,
                                        ROUND_LOG.setdefault(self.name, []), jgain, last)
                except Exhausted:
                    runner.stats.stopped = runner.walker.budget.stopped
                return original(runner, base)

            sweeps = shortcutter.Shortcutter.corner_cuts

            def corner_cuts(runner, current):
                # the same sweeps one at a time, each one's gain recorded (the last: did the cuts converge?)
                schedule = runner.schedule
                runner.schedule = dataclasses.replace(schedule, max_sweeps=1)
                gains = runner.__dict__.setdefault("sweep_gains", [])
                try:
                    for _ in range(schedule.max_sweeps):
                        before = current
                        current = sweeps(runner, current)
                        gains.append((before - current) / before)
                        if before - current <= schedule.tolerance * before:
                            break
                finally:
                    runner.schedule = schedule
                return current

            shortcutter.Shortcutter.final_gate = gate
            shortcutter.Shortcutter.corner_cuts = corner_cuts
            try:
                return super().shorten_states(core, states)
            finally:
                shortcutter.Shortcutter.final_gate = original
                shortcutter.Shortcutter.corner_cuts = sweeps

    return _Gated


def _reversed(path):
    """``path`` (a SegmentPath) walked the other way: its segments on the same motions, ends swapped."""
    segs = [Segment(seg.y, seg.x, seg.n, seg.n - seg.i1, seg.n - seg.i0) for seg in reversed(path.segs)]
    return SegmentPath(path.states[::-1], segs)


class _JumpsBothWays(TautDropIn):
    """Step 2 from both ends (symmetric spaces): the jumps over the input and over the reversed input, the shorter
    jump path cut. The reversed jumps' motions were tested goal-first (the same states up to rounding where the
    space's interpolation is symmetric); the bench's ``own`` column re-checks the results in the path's direction."""

    name = "TautDropIn+jumps-both-ways"

    def shorten_states(self, core, states):
        if not self.traits.symmetric_distance:
            return super().shorten_states(core, states)
        original = shortcutter.Shortcutter.greedy_jumps

        def greedy_jumps(runner):
            original(runner)
            forward, distance = runner.path, runner.distance
            try:
                back = runner._jump_round(SegmentPath.of_input(runner.points[::-1], runner.segment_count),
                                          runner.schedule.dense)
            except ValueError:           # a piece the reversed jumps could not pass: the forward jumps stand
                return
            if back.length(distance) < forward.length(distance):
                runner.path = _reversed(back)

        shortcutter.Shortcutter.greedy_jumps = greedy_jumps
        try:
            return super().shorten_states(core, states)
        finally:
            shortcutter.Shortcutter.greedy_jumps = original


def schedule_variant(text):
    """A TautDropIn whose METRIC schedule has the fields ``text`` gives (``"standoff=1.0,long_gain=0.01"``)."""
    changes = {}
    for item in text.split(","):
        key, _, value = item.partition("=")
        kind = type(getattr(dropin.METRIC, key))
        changes[key] = value == "True" if kind is bool else kind(value)

    class _Scheduled(TautDropIn):
        name = f"TautDropIn[{text}]"

        def shorten_states(self, core, states):
            saved = dropin.METRIC
            dropin.METRIC = dataclasses.replace(saved, **changes)
            try:
                return super().shorten_states(core, states)
            finally:
                dropin.METRIC = saved

    return _Scheduled


VARIANTS = {"round2": _Round2, "round2-inplace": _Round2InPlace, "partial": _Partial, "steps": _Steps, "then-simplifyMax": _ThenSimplifyMax,
            "both-ways": _BothWays, "jumps-both-ways": _JumpsBothWays}


def summarize(result, methods):
    """Per method: (trials, mean, p95, max of the per-trial length ratio, median calls ratio, 10x collisions, worst)."""
    rows = {}
    for name in methods:
        ratios, calls, times, worst, c10 = [], [], [], [], 0
        for map_name, entry in result["maps"].items():
            for run in entry["runs"]:
                got, ref = run["methods"].get(name), run["methods"].get(REFERENCE)
                if not run.get("solved") or not got or not ref or "length" not in got or "length" not in ref:
                    continue
                ratios.append(got["length"] / ref["length"])
                calls.append(got["validity_calls"] / max(1, ref["validity_calls"]))
                if got.get("time_ms") and ref.get("time_ms"):
                    times.append(got["time_ms"] / ref["time_ms"])
                worst.append((ratios[-1], map_name, run["trial"], run["seed"]))
                c10 += bool(got.get("collides_10x"))
        if not ratios:
            continue
        p95 = float(np.percentile(ratios, 95))           # numpy's linear percentile, as the bench's report
        rows[name] = (len(ratios), statistics.mean(ratios), p95, max(ratios), statistics.median(calls), c10,
                      sorted(worst)[-3:], statistics.median(times) if times else float("nan"))
    return rows


def worst_trials(result, methods, count=3):
    """TautDropIn's ``count`` worst trials against the reference: ``(map, trial, seed, {method: length})``."""
    found = []
    for map_name, entry in result["maps"].items():
        for run in entry["runs"]:
            got = {name: run["methods"].get(name) or {} for name in methods}
            if run.get("solved") and all("length" in got[n] for n in ("TautDropIn", REFERENCE)):
                ratio = got["TautDropIn"]["length"] / got[REFERENCE]["length"]
                found.append((ratio, map_name, run["trial"], run["seed"],
                              {n: g["length"] for n, g in got.items() if "length" in g}))
    return [item[1:] for item in sorted(found, key=lambda item: item[0])[-count:]]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--variants", nargs="*", default=[],
                        help=f"{', '.join(sorted(VARIANTS))}, or FIELD=VALUE,... of the METRIC schedule")
    parser.add_argument("bench", nargs=argparse.REMAINDER, help="-- then ptr-ompl bench's arguments")
    args = parser.parse_args(argv)
    bench = [a for a in args.bench if a != "--"]
    classes = [VARIANTS[v] if v in VARIANTS else gated_variant(v) if v.startswith("r2:") else schedule_variant(v)
               for v in args.variants]
    methods = ["TautDropIn"] + [cls.name for cls in classes] + [REFERENCE]
    for cls in classes:
        register_post_processor(cls.name, cls)
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "bench.json"
        status = cli.main(["bench", *bench, "--methods", *methods, "--jobs", "1", "--json", str(out)])
        if status:
            return status
        result = json.loads(out.read_text())
    print(f"\nper trial / {REFERENCE}: trials, length ratio mean, p95, max; median calls ratio; median time ratio; results colliding at 10x")
    for name, (n, mean, p95, top, calls, c10, worst, times) in summarize(result, methods).items():
        print(f"{name:22s} {n:4d} {mean:7.3f} {p95:7.3f} {top:7.3f} {calls:7.2f} {times:7.2f} {c10:4d}   worst: "
              + ", ".join(f"{m} trial {t} ({r:.3f})" for r, m, t, _ in worst))
    print("\nTautDropIn's worst trials, every method's length:")
    for m, trial, seed, lengths in worst_trials(result, methods):
        print(f"  {m} trial {trial} (seed {seed}): " + ", ".join(f"{n} {v:.4g}" for n, v in lengths.items()))
    if STEP_LENGTHS:
        order = [(m, run["trial"]) for m, entry in result["maps"].items() for run in entry["runs"]
                 if run.get("solved") and "length" in (run["methods"].get(_Steps.name) or {})]
        print(f"\nlengths after each step of {_Steps.name} (input, step 2's jumps, steps 3-4, the result):")
        for (m, trial), rec in zip(order, STEP_LENGTHS):
            print(f"  {m} trial {trial}: " + " ".join(f"{key} {value:.4g}" for key, value in rec.items()))
    for name, log in ROUND_LOG.items():
        order = [(m, run["trial"]) for m, entry in result["maps"].items() for run in entry["runs"]
                 if run.get("solved") and "length" in (run["methods"].get(name) or {})]
        print(f"\n{name}, per call: lengths (input, jumps, cuts, second round), vertices (input, jumps, cuts), calls")
        for (m, trial), rec in zip(order, log):
            print(f"  {m} trial {trial}: " + " ".join(f"{k} {v:.4g}" for k, v in rec.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
