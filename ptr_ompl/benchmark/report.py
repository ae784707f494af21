"""Benchmark results: per-method summaries, the paper's table, the extended table, targets, CSV.

Everything here works on the result of :func:`ptr_ompl.benchmark.run_benchmark`: the
summaries from the trials' :class:`~ptr_ompl.benchmark.records.TrialRecord`, the tables
from the summaries; nothing runs OMPL.
"""

from __future__ import annotations

import csv
import math
from dataclasses import fields

import numpy as np

from .records import MethodError, MethodSkipped, PathRecord

__all__ = [
    "PAPER_TABLES",
    "TARGET_TIME_SHARE",
    "TARGET_CHECKS_PER_WAYPOINT",
    "TARGET_LENGTH_SHARE",
    "summarize_map",
    "taut_share_text",
    "format_tables",
    "format_map_tables",
    "map_targets",
    "versus_ptr",
    "versus_reference",
    "per_trial_ratios",
    "write_csv",
    "summarize_budget",
    "outcome_counts",
    "pair_targets",
    "format_problem_set",
    "problem_set_groups",
]

# Tables 2-5 of the paper (means over 100 trials): length in px, planning time in ms.
PAPER_TABLES = {
    "map1": {"rrt_length": 1932.0, "ptr_length": 1403.0, "rrt_time_ms": 687.0, "ptr_time_ms": 688.0},
    "map2": {"rrt_length": 969.0, "ptr_length": 799.0, "rrt_time_ms": 10.0, "ptr_time_ms": 11.0},
    "map3": {"rrt_length": 591.0, "ptr_length": 529.0, "rrt_time_ms": 6.0, "ptr_time_ms": 7.0},
    "map4": {"rrt_length": 1533.0, "ptr_length": 1304.0, "rrt_time_ms": 1526.0, "ptr_time_ms": 1527.0},
}

# The project's targets for PTR, checked on every benchmark run.
TARGET_TIME_SHARE = 0.05             # PTR's median time / RRT's median planning time
TARGET_CHECKS_PER_WAYPOINT = 2.0     # PTR's motion checks per input waypoint, mean over trials
TARGET_LENGTH_SHARE = 0.95           # PTR's mean length / RRT's mean length

# A length this close to the taut string (relative) counts as reaching it.
_HOMOTOPIC_TOLERANCE = 1e-9

# A CSV row: the trial and the method, every field of its PathRecord (records.py), then ratios to the
# trial's raw path, the map's optimum and the raw path's taut string.
_RECORD_FIELDS = tuple(f.name for f in fields(PathRecord))
_CSV_FIELDS = ("map", "trial", "seed", "method", "solved", "error", "skipped", *_RECORD_FIELDS,
               "time_ratio", "length_pct_rrt", "length_pct_optimal", "homotopic_gap_pct")
# what planning cost, the planner's row of a trial it did not solve (it has no path to measure)
_PLANNING_FIELDS = ("time_ms", "checker_ms", "motion_checks", "validity_calls")


def _mean(values):
    return float(np.mean(values)) if len(values) else math.nan


def _median(values):
    return float(np.median(values)) if len(values) else math.nan


def _std(values):
    # Sample standard deviation (ddof=1), the usual spread of a mean's trials; 0 for one trial.
    return float(np.std(values, ddof=1)) if len(values) > 1 else (0.0 if len(values) else math.nan)


def _numbers(records, ok, key):
    """``records[k].key`` for k in ``ok`` as floats; None (not counted) becomes NaN."""
    values = [getattr(records[k], key) for k in ok]
    return np.array([math.nan if v is None else float(v) for v in values], dtype=float)


def _finite_mean(values):
    """The mean of the recorded (finite) values; NaN when none is (a method without that counter)."""
    return _mean(values[np.isfinite(values)])


def _own_us_per_call(records, ok):
    """Per trial, the method's own overhead per validity call in microseconds: (time - checker time) / calls.

    NaN where the checker time was not recorded or the method made no validity call.
    """
    time_ms, checker_ms = _numbers(records, ok, "time_ms"), _numbers(records, ok, "checker_ms")
    calls = _numbers(records, ok, "validity_calls")
    with np.errstate(divide="ignore", invalid="ignore"):
        own = 1000.0 * (time_ms - checker_ms) / calls
    return np.where(calls > 0, own, math.nan)


def _flag_mean(records, ok, key):
    """The share of True among the records that have ``key`` set (NaN when none has)."""
    values = [getattr(records[k], key) for k in ok if getattr(records[k], key) is not None]
    return _mean(np.array(values, dtype=float))


def _with_path(records):
    """The indices of the records that are a PathRecord (the method made a path)."""
    return [k for k, r in enumerate(records) if isinstance(r, PathRecord)]


def _summary(records, rrt_records, raw_states, homotopic, optimal):
    """Statistics of one method over the trials where it produced a path (``records``: its outcome per solved
    trial, None where it did not run)."""
    ok = _with_path(records)
    length = _numbers(records, ok, "length")
    time_ms = _numbers(records, ok, "time_ms")
    rrt_time = _numbers(rrt_records, ok, "time_ms")
    checks = _numbers(records, ok, "motion_checks")
    waypoints = np.array([raw_states[k] for k in ok], dtype=float)
    taut = np.array([homotopic[k] for k in ok], dtype=float)
    # The taut string is defined only for a raw path valid under the exact check (with --checker
    # discrete some are not): the taut columns are over the trials that have one.
    has_taut = np.isfinite(taut)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = time_ms / rrt_time
        gap = 100.0 * (length[has_taut] / taut[has_taut] - 1.0)
    summary = {
        "trials": len(ok),
        "errors": sum(1 for r in records if isinstance(r, MethodError)),
        "length_mean": _mean(length),
        "length_std": _std(length),
        "length_median": _median(length),
        "length_pct_optimal": 100.0 * _mean(length) / optimal if optimal > 0 else math.nan,
        "time_ms_median": _median(time_ms),
        "time_ms_mean": _mean(time_ms),
        "time_ratio_median": _median(ratio),
        "states_mean": _mean(_numbers(records, ok, "states")),
        "checks_per_waypoint_mean": _mean(checks / waypoints),
        "motion_checks_mean": _mean(checks),
        "validity_calls_mean": _mean(_numbers(records, ok, "validity_calls")),
        "validity_calls_median": _median(_numbers(records, ok, "validity_calls")),
        "valid_own_fraction": _flag_mean(records, ok, "valid_own"),
        "valid_exact_fraction": _flag_mean(records, ok, "valid_exact"),
        "collides_10x_fraction": _flag_mean(records, ok, "collides_10x"),
        "skipped": sum(1 for r in records if isinstance(r, MethodSkipped)),
        "homotopic_gap_pct_mean": _mean(gap),
        "below_homotopic_fraction": _mean((length[has_taut] < taut[has_taut] * (1.0 - _HOMOTOPIC_TOLERANCE))
                                          .astype(float)),
        "taut_trials": int(has_taut.sum()),
        "checker_ms_median": _median(_numbers(records, ok, "checker_ms")),
        "own_us_per_call_median": _median(_own_us_per_call(records, ok)),
        "cache_hits_mean": _finite_mean(_numbers(records, ok, "cache_hits")),
    }
    inputs = [records[k].input_checks for k in ok if records[k].input_checks is not None]
    if inputs:
        summary["input_checks_mean"] = _mean(np.array(inputs, dtype=float))
        summary["checks_per_waypoint_without_input_mean"] = _mean(
            (checks - np.array(inputs, dtype=float)) / waypoints)
    errors = [r.error for r in records if isinstance(r, MethodError)]
    if errors:
        summary["first_error"] = errors[0]
    skips = [r.skipped for r in records if isinstance(r, MethodSkipped)]
    if skips:
        summary["skip_reason"] = skips[0]
    return summary


def summarize_budget(runs):
    """``{method: {budget: {"length_mean", "length_median", "validity_calls_mean", "motion_checks_mean",
    "valid_exact_fraction", "stopped_fraction", "trials"}}}`` from the ``budget`` records of solved trials
    (``stopped_fraction``: the share of runs the budget cut short)."""
    table = {}
    for run in runs:
        for method, sweep in run.budget.items():
            for budget, record in sweep.items():
                table.setdefault(method, {}).setdefault(budget, []).append(record)
    out = {}
    for method, sweeps in table.items():
        out[method] = {}
        for budget, records in sweeps.items():
            ok = _with_path(records)
            out[method][budget] = {
                "trials": len(ok),
                "length_mean": _mean(_numbers(records, ok, "length")),
                "length_median": _median(_numbers(records, ok, "length")),
                "time_ms_median": _median(_numbers(records, ok, "time_ms")),
                "motion_checks_mean": _mean(_numbers(records, ok, "motion_checks")),
                "validity_calls_mean": _mean(_numbers(records, ok, "validity_calls")),
                "valid_exact_fraction": _flag_mean(records, ok, "valid_exact"),
                "stopped_fraction": _flag_mean(records, ok, "budget_stopped"),
            }
    return out


REFERENCE = "simplifyMax"      # the per-trial comparison's reference: OMPL's strongest stock simplifier


def per_trial_ratios(solved, name, key, reference=REFERENCE):
    """Per solved trial where both made a path: (its TrialRecord, ``name``'s ``key`` / the reference's ``key``)."""
    out = []
    for run in solved:
        mine, theirs = run.path_record(name), run.path_record(reference)
        if mine is None or theirs is None:
            continue
        a, b = getattr(mine, key), getattr(theirs, key)
        if a is None or b is None or not (math.isfinite(a) and math.isfinite(b)) or b <= 0:
            continue
        out.append((run, a / b))
    return out


def versus_reference(solved, name, reference=REFERENCE):
    """Per-trial ratios of ``name`` to ``reference`` on the same raw path: what one user sees, not the mean.

    ``{"trials", "length_ratio_mean", "length_ratio_p95", "length_ratio_max", "worst_trial",
    "worst_problem", "calls_ratio_median", "time_ratio_median"}`` (lengths: the worst trial is the one of
    the largest length ratio, ``worst_problem`` its problem-set problem, None on a map; p95: numpy's
    linear percentile), or None where no trial has both paths.
    """
    lengths = per_trial_ratios(solved, name, "length", reference)
    if not lengths:
        return None
    values = np.array([r for _, r in lengths], dtype=float)
    worst = max(lengths, key=lambda item: item[1])
    calls = np.array([r for _, r in per_trial_ratios(solved, name, "validity_calls", reference)], dtype=float)
    times = np.array([r for _, r in per_trial_ratios(solved, name, "time_ms", reference)], dtype=float)
    return {
        "reference": reference,
        "trials": len(lengths),
        "length_ratio_mean": _mean(values),
        "length_ratio_p95": float(np.percentile(values, 95)),
        "length_ratio_max": float(values.max()),
        "worst_trial": int(worst[0].trial),
        "worst_problem": worst[0].problem,
        "calls_ratio_median": _median(calls),
        "time_ratio_median": _median(times),
    }


def summarize_map(runs, methods, optimal_length):
    """The ``maps[name]`` entry of the result from one map's trials (their TrialRecords).

    The planner's raw paths are summarized under ``"RRT"`` whatever the planner, each method under its name.
    """
    solved = [r for r in runs if r.solved]
    rrt = [r.raw for r in solved]
    raw_states = [r.raw.states for r in solved]
    homotopic = [r.homotopic_length for r in solved]
    summaries = {"RRT": _summary(rrt, rrt, raw_states, homotopic, optimal_length)}
    for name in methods:
        records = [r.methods.get(name) for r in solved]
        summaries[name] = _summary(records, rrt, raw_states, homotopic, optimal_length)
    rrt_mean = summaries["RRT"]["length_mean"]
    for summary in summaries.values():
        summary["length_pct_rrt"] = 100.0 * summary["length_mean"] / rrt_mean if rrt_mean else math.nan
    for name in methods:
        if name != REFERENCE and REFERENCE in methods:
            summaries[name]["versus_" + REFERENCE] = versus_reference(solved, name)
    combined = [r.raw.time_ms + ptr.time_ms for r in solved if (ptr := r.path_record("PTR")) is not None]
    return {
        "optimal_length": float(optimal_length),
        "trials": len(runs),
        "failures": len(runs) - len(solved),
        "failed_trials": [r.trial for r in runs if not r.solved],
        "homotopic_length_mean": _mean(np.array([h for h in homotopic if math.isfinite(h)], dtype=float)),
        "taut_trials": sum(1 for h in homotopic if math.isfinite(h)),
        "rrt_plus_ptr_time_ms_mean": _mean(np.array(combined, dtype=float)),
        "methods": summaries,
    }


# A result longer than its input by more than this share (rounding of the same sum aside) is longer.
_LONGER_TOLERANCE = 1e-12


def outcome_counts(runs, methods):
    """``{method: {...}}`` over ``runs`` (TrialRecords), the planner's raw paths as ``"RRT"``: ``trials`` (all),
    ``solved`` (the planner's exact solutions), ``results`` (the method's paths), ``length_mean``,
    ``validity_calls_median``, ``time_ms_median``, and how many results ``collide_10x`` (at resolution / 10),
    are ``invalid_own`` (under the run's own checker), ``longer`` than the raw path or moved an end
    (``ends_moved``)."""
    solved = [r for r in runs if r.solved]
    out = {}
    for name in ("RRT", *methods):
        records = [r.raw if name == "RRT" else r.path_record(name) for r in solved]
        pairs = [(rec, r.raw) for rec, r in zip(records, solved) if rec is not None]
        out[name] = {
            "trials": len(runs),
            "solved": len(solved),
            "results": len(pairs),
            "length_mean": _mean(np.array([rec.length for rec, _ in pairs], dtype=float)),
            "validity_calls_median": _median(np.array([rec.validity_calls for rec, _ in pairs], dtype=float)),
            "time_ms_median": _median(np.array([rec.time_ms for rec, _ in pairs], dtype=float)),
            "collide_10x": sum(1 for rec, _ in pairs if rec.collides_10x),
            "invalid_own": sum(1 for rec, _ in pairs if not rec.valid_own),
            "longer": sum(1 for rec, raw in pairs if rec.length > raw.length * (1.0 + _LONGER_TOLERANCE)),
            "ends_moved": sum(1 for rec, _ in pairs if rec.ends_kept is False),
            "errors": sum(1 for r in solved if isinstance(r.methods.get(name), MethodError)),
        }
    return out


def pair_targets(counts, method="TautDropIn", baseline="simplifyMax"):
    """``method`` against ``baseline`` in :func:`outcome_counts`' ``counts``: ``{name: (ratio or count pair,
    met)}`` for the mean length, median validity calls, median time (ratios, met when <= 1) and the results
    colliding at 10x (``(method's, baseline's)``, met when no more); empty when either has no result."""
    a, b = counts.get(method), counts.get(baseline)
    if not a or not b or not a["results"] or not b["results"]:
        return {}
    out = {}
    for key in ("length_mean", "validity_calls_median", "time_ms_median"):
        ratio = a[key] / b[key] if b[key] else math.nan
        out[key] = (ratio, bool(ratio <= 1.0))
    out["collide_10x"] = ((a["collide_10x"], b["collide_10x"]), a["collide_10x"] <= b["collide_10x"])
    return out


def problem_set_groups(result):
    """``[(label, runs)]``: each family of a problem-set run, then all of them pooled."""
    groups = [(name, entry.get("runs", [])) for name, entry in result["maps"].items()]
    if len(groups) > 1:
        groups.append(("pooled", [run for _, runs in groups for run in runs]))
    return groups


def format_problem_set(result, method="TautDropIn", baseline="simplifyMax"):
    """A problem-set run's text block: per family and pooled, every method's counts, and ``method`` against
    ``baseline``; '' for a run on maps."""
    if not result["config"].get("problem_set"):
        return ""
    methods = result["config"]["methods"][1:]
    rows = [f"== problem set {result['config']['problem_set']}: per family and pooled ==", "",
            f"{'family':18s}{'method':22s}{'results':>9s}{'length':>9s}{'calls med':>11s}{'ms med':>10s}"
            f"{'10x':>6s}{'invalid':>9s}{'longer':>8s}{'ends':>6s}"]
    for label, runs in problem_set_groups(result):
        counts = outcome_counts(runs, methods)
        for name, c in counts.items():
            rows.append(f"{label:18s}{name:22s}{c['results']:>4d}/{c['trials']:<4d}{_fmt(c['length_mean'], '9.3f')}"
                        f"{_fmt(c['validity_calls_median'], '11.0f')}{_fmt(c['time_ms_median'], '10.1f')}"
                        f"{c['collide_10x']:>6d}{c['invalid_own']:>9d}{c['longer']:>8d}{c['ends_moved']:>6d}")
        targets = pair_targets(counts, method, baseline)
        if targets:
            (length, _), (calls, _), (ms, _) = (targets[k] for k in ("length_mean", "validity_calls_median",
                                                                    "time_ms_median"))
            (mine, theirs), _ = targets["collide_10x"]
            rows.append(f"{'':18s}{method} / {baseline}: length {length:.3f}x, calls {calls:.3f}x, time {ms:.3f}x, "
                        f"10x collisions {mine} against {theirs}")
    rows.append("  (results: paths made / trials, the planner's row: trials solved; length: mean; calls, ms: medians over the results; 10x: results "
                "colliding at resolution / 10; invalid: under the run's own checker; longer: than the raw path; "
                "ends: results whose first or last state moved)")
    return "\n".join(rows)


def map_targets(entry):
    """PTR's three targets on one map: ``{name: (measured, limit, met)}``; empty without PTR."""
    methods = entry["methods"]
    ptr, rrt = methods.get("PTR"), methods["RRT"]
    if ptr is None or not ptr["trials"]:
        return {}
    time_share = ptr["time_ms_median"] / rrt["time_ms_median"]
    checks = ptr.get("checks_per_waypoint_without_input_mean", ptr["checks_per_waypoint_mean"])
    length_share = ptr["length_mean"] / rrt["length_mean"]
    return {
        "time_share": (time_share, TARGET_TIME_SHARE, bool(time_share <= TARGET_TIME_SHARE)),
        "checks_per_waypoint": (checks, TARGET_CHECKS_PER_WAYPOINT, bool(checks <= TARGET_CHECKS_PER_WAYPOINT)),
        "length_share": (length_share, TARGET_LENGTH_SHARE, bool(length_share <= TARGET_LENGTH_SHARE)),
    }


def _verdict(met):
    return "met" if met else "NOT met"


def _targets_line(name, entry):
    targets = map_targets(entry)
    if not targets:
        return f"targets {name}: PTR not run"
    ptr = entry["methods"]["PTR"]
    share, limit, met = targets["time_share"]
    text = [f"time {100 * share:.1f}% of RRT (median/median; median of per-trial ratios "
            f"{100 * ptr['time_ratio_median']:.1f}%) <= {100 * limit:.0f}%: {_verdict(met)}"]
    checks, limit, met = targets["checks_per_waypoint"]
    with_input = ptr["checks_per_waypoint_mean"]
    text.append(f"checks/waypoint {checks:.2f} <= {limit:g}: {_verdict(met)} "
                f"({with_input:.2f} counting its input validation)")
    share, limit, met = targets["length_share"]
    text.append(f"length {100 * share:.1f}% of RRT <= {100 * limit:.0f}%: {_verdict(met)}")
    return f"targets {name}: " + "; ".join(text)


def _paper_table(name, entry):
    rrt, ptr = entry["methods"]["RRT"], entry["methods"].get("PTR")
    length_label = f"Path length ({entry.get('units', 'px')})"
    rows = [f"{'':20s}{'RRT':>18s}{'RRT + PTR':>18s}"]
    if ptr is None or not ptr["trials"]:
        rows.append(f"{length_label:20s}{rrt['length_mean']:12.0f} (100%){'-':>18s}")
        rows.append(f"{'Planning time (ms)':20s}{rrt['time_ms_mean']:12.1f} (100%){'-':>18s}")
        return rows
    combined = entry["rrt_plus_ptr_time_ms_mean"]
    rows.append(f"{length_label:20s}{rrt['length_mean']:12.0f} (100%)"
                f"{ptr['length_mean']:12.0f} ({100 * ptr['length_mean'] / rrt['length_mean']:3.0f}%)")
    rows.append(f"{'Planning time (ms)':20s}{rrt['time_ms_mean']:12.1f} (100%)"
                f"{combined:12.1f} ({100 * combined / rrt['time_ms_mean']:3.0f}%)")
    paper = PAPER_TABLES.get(name)
    if paper is not None:
        rows.append(f"{'paper: length':20s}{paper['rrt_length']:12.0f} (100%){paper['ptr_length']:12.0f} "
                    f"({100 * paper['ptr_length'] / paper['rrt_length']:3.0f}%)")
        rows.append(f"{'paper: time':20s}{paper['rrt_time_ms']:12.0f} (100%){paper['ptr_time_ms']:12.0f} "
                    f"({100 * paper['ptr_time_ms'] / paper['rrt_time_ms']:3.0f}%)")
    return rows


def versus_ptr(summary, ptr):
    """'beats PTR: shorter & faster' (mean length, median time), or '' when it beats PTR in neither."""
    if ptr is None or not ptr["trials"] or not summary["trials"]:
        return ""
    wins = []
    if summary["length_mean"] < ptr["length_mean"]:
        wins.append("shorter")
    if summary["time_ms_median"] < ptr["time_ms_median"]:
        wins.append("faster")
    return "beats PTR: " + " & ".join(wins) if wins else ""


def _fmt(value, spec):
    """``value`` formatted by ``spec``; "-" (padded to the spec's width) for None, NaN and infinities."""
    if isinstance(value, (int, float)) and math.isfinite(value):
        return format(value, spec)
    width = spec.lstrip("+-").split(".")[0]
    return "-".rjust(int(width) if width.isdigit() else 1)


def _percent(value):
    return _fmt(100 * value, '5.0f') + "%" if isinstance(value, float) and math.isfinite(value) else "    -"


def _extended_table(entry, planner="RRT"):
    header = (f"{'method':28s}{'length':>9s}{'sd':>7s}{'%RRT':>7s}{'%opt':>7s}{'taut gap':>9s}{'<taut':>6s}"
              f"{'ms med':>9s}{'ms mean':>9s}{'xRRT':>8s}{'states':>8s}{'checks':>10s}{'chk/wp':>8s}"
              f"{'valid':>7s}{'calls':>10s}{'us/call':>9s}{'own':>7s}{'10x':>6s}  vs PTR")
    rows = [header, "-" * len(header)]
    ptr = entry["methods"].get("PTR")
    for name, s in entry["methods"].items():
        label = f"{planner} (planning)" if name == "RRT" else name
        if not s["trials"]:
            if s.get("skipped"):
                rows.append(f"{label:28s}  not run: {s.get('skip_reason', '')}")
            else:
                rows.append(f"{label:28s}  no result ({s['errors']} errors: {s.get('first_error', '')})")
            continue
        rows.append(
            f"{label:28s}{_fmt(s['length_mean'], '9.1f')}{_fmt(s['length_std'], '7.1f')}"
            f"{_fmt(s['length_pct_rrt'], '7.1f')}{_fmt(s['length_pct_optimal'], '7.1f')}"
            f"{_fmt(s['homotopic_gap_pct_mean'], '+8.1f')}%{_fmt(100 * s['below_homotopic_fraction'], '5.0f')}%"
            f"{_fmt(s['time_ms_median'], '9.2f')}{_fmt(s['time_ms_mean'], '9.2f')}"
            f"{_fmt(s['time_ratio_median'], '8.3f')}{_fmt(s['states_mean'], '8.1f')}"
            f"{_fmt(s['motion_checks_mean'], '10.1f')}{_fmt(s['checks_per_waypoint_mean'], '8.2f')}"
            f"{_fmt(100 * s['valid_exact_fraction'], '6.0f')}%{_fmt(s.get('validity_calls_mean', math.nan), '10.1f')}"
            f"{_fmt(s.get('own_us_per_call_median', math.nan), '9.2f')}"
            f" {_percent(s.get('valid_own_fraction', math.nan))}{_percent(s.get('collides_10x_fraction', math.nan))}"
            f"  {'' if name == 'RRT' else versus_ptr(s, ptr)}"
        )
        if s["errors"]:
            rows.append(f"{'':28s}  {s['errors']} trial(s) raised: {s.get('first_error', '')}")
    return rows


def versus_reference_rows(entry, reference=REFERENCE):
    """Per trial against ``reference``: the mean, 95th percentile and maximum length ratio, as text rows."""
    found = [(name, s["versus_" + reference]) for name, s in entry["methods"].items()
             if s.get("versus_" + reference)]
    if not found:
        return []
    rows = [f"{'per trial / ' + reference:28s}{'trials':>7s}{'length':>8s}{'p95':>8s}{'max':>8s}{'worst':>7s}"
            f"{'calls':>8s}{'time':>8s}"]
    for name, v in found:
        rows.append(f"{name:28s}{v['trials']:7d}{_fmt(v['length_ratio_mean'], '8.3f')}"
                    f"{_fmt(v['length_ratio_p95'], '8.3f')}{_fmt(v['length_ratio_max'], '8.3f')}{v['worst_trial']:7d}"
                    f"{_fmt(v['calls_ratio_median'], '8.2f')}{_fmt(v['time_ratio_median'], '8.2f')}")
    rows.append("  (length: mean of the per-trial ratio, its 95th percentile and maximum; worst: that trial; "
                "calls, time: median per-trial ratio)")
    return rows


def _budget_table(entry):
    budget = entry.get("budget")
    if budget is None:
        return []
    if not budget:
        return ["budget sweep: no selected post-processor takes max_checks yet; nothing to sweep"]
    rows = [f"{'budget (max_checks)':28s}{'budget':>8s}{'length':>9s}{'median':>9s}{'ms med':>9s}{'checks':>10s}"
            f"{'calls':>10s}{'valid':>7s}{'cut':>6s}"]
    for method, sweep in budget.items():
        for key, s in sweep.items():
            rows.append(f"{method:28s}{key:>8s}{_fmt(s['length_mean'], '9.1f')}"
                        f"{_fmt(s.get('length_median', math.nan), '9.1f')}{_fmt(s['time_ms_median'], '9.2f')}"
                        f"{_fmt(s['motion_checks_mean'], '10.1f')}{_fmt(s['validity_calls_mean'], '10.1f')}"
                        f"{_fmt(100 * s['valid_exact_fraction'], '6.0f')}%"
                        f"{_fmt(100 * s.get('stopped_fraction', math.nan), '5.0f')}%")
    rows.append("  (max_checks counts motion checks, TautDropIn's validity calls; checks and calls include "
                "the input's validation; cut: runs the budget stopped)")
    return rows


def taut_share_text(entry):
    """'' when every solved trial's raw path has a taut string, else ' (N of M raw paths valid exactly)'."""
    solved = entry["trials"] - entry["failures"]
    have = entry.get("taut_trials", solved)
    return "" if have == solved else f" ({have} of {solved} raw paths valid exactly)"


def format_map_tables(name, entry, planner="RRT"):
    """The paper's table, the extended table and the targets line of one map, as text."""
    failures = entry["failures"]
    units = entry.get("units", "px")
    head = (f"== {name}: {entry['trials']} trials, {failures} failure(s)"
            f"{' (trials ' + ', '.join(map(str, entry['failed_trials'])) + ')' if failures else ''}; "
            f"optimum {_fmt(entry['optimal_length'], '.1f')} {units}; mean taut string of the raw paths "
            f"{_fmt(entry['homotopic_length_mean'], '.1f')} {units}{taut_share_text(entry)} ==")
    rows = [head, ""]
    rows += _paper_table(name, entry)
    rows += ["", *_extended_table(entry, planner), "", _targets_line(name, entry)]
    versus = versus_reference_rows(entry)
    if versus:
        rows += ["", *versus]
    budget = _budget_table(entry)
    if budget:
        rows += ["", *budget]
    return "\n".join(rows)


_LEGEND = (
    "length: mean, in the map's units (sd: sample std) over solved trials; %RRT: mean length / RRT's mean length; "
    "%opt: / the exact shortest path; taut gap: mean of (length / taut string of that trial's raw path - 1), over "
    "the trials whose raw path is valid exactly (the taut string needs one); "
    "<taut: trials shorter than the taut string (the method left the raw path's homotopy class); "
    "ms: the method's own time (RRT: planning time); xRRT: median over trials of time / that trial's "
    "planning time; checks: motion checks spent (ptr_ompl's post-processors: including validating "
    "the input path; '-': not countable, OMPL's DiscreteMotionValidator keeps its count); chk/wp: checks "
    "per raw-path waypoint; valid: exact check of the result (with --robot: the robot's state test re-checked "
    "at resolution / 100); calls: state-validity calls, counted inside the checker; us/call: the method's own "
    "overhead per validity call, median over trials of (its time - the time inside the validity checker) / its "
    "calls, in microseconds; own: valid under the run's own checker; 10x: results that collide at resolution / 10 (--checker discrete)."
)


def format_tables(result):
    """Every map's tables and targets line, and a legend, as one text block."""
    config = result["config"]
    planner = config.get("planner_name", "RRT")
    step = config.get("planner_range_text", "map step")       # a robot's: the map's step, the scene's, OMPL's
    head = (f"RRT (range = {step}, default goal bias)" if planner == "RRT" else
            f"{planner} (range = {step} where it has one, first exact solution)")
    checker = config.get("checker", "exact")
    where = {"exact": "exact checkers", "si": "exact checkers behind si.checkMotion (no fast path)",
             "discrete": f"OMPL's discrete motion validator at resolution {config.get('resolution')}",
             "raster": f"one pixel lookup per state behind OMPL's discrete motion validator at resolution "
                       f"{config.get('resolution')}"}[checker]
    if config.get("robot"):
        where = f"robot {config['robot']}: {config.get('state_space')}, " + where
    blocks = [f"{head} + post-processors; {config['trials']} trials per map, "
              f"seed {config['seed']} (trial k: seed + k); rope delta {config['rope_delta']}; "
              f"simplify budget {config['simplify_time']:g} s; {where}"]
    for name, entry in result["maps"].items():
        blocks.append(format_map_tables(name, entry, planner))
    problem_set = format_problem_set(result)
    if problem_set:
        blocks.append(problem_set)
    blocks.append(_LEGEND)
    return "\n\n".join(blocks)


def _csv_rows(result):
    for name, entry in result["maps"].items():
        optimal = entry["optimal_length"]
        for run in entry.get("runs", []):
            raw = run.raw
            for method, record in [("RRT", raw), *run.methods.items()]:
                row = {"map": name, "trial": run.trial, "seed": run.seed, "method": method, "solved": run.solved,
                       "error": record.error if isinstance(record, MethodError) else "",
                       "skipped": record.skipped if isinstance(record, MethodSkipped) else ""}
                if isinstance(record, PathRecord) and run.solved:
                    length = record.length
                    row.update({key: getattr(record, key) for key in _RECORD_FIELDS})
                    row.update(time_ratio=record.time_ms / raw.time_ms if raw.time_ms > 0 else "",
                               length_pct_rrt=100.0 * length / raw.length,
                               length_pct_optimal=100.0 * length / optimal,
                               homotopic_gap_pct=100.0 * (length / run.homotopic_length - 1.0))
                elif record is raw:
                    row.update({key: getattr(raw, key) for key in _PLANNING_FIELDS})
                yield {k: ("" if v is None else v) for k, v in row.items()}


def write_csv(result, filename):
    """One row per (map, trial, method): the raw numbers behind the tables (the records' fields, and ratios)."""
    with open(filename, "w", newline="", encoding="utf-8") as handle:
        writer = csv.DictWriter(handle, fieldnames=_CSV_FIELDS)
        writer.writeheader()
        for row in _csv_rows(result):
            writer.writerow(row)
