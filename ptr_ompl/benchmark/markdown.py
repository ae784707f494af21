"""The results document (``ptr-ompl bench --markdown docs/results.md``) written from one benchmark run.

Every number in it comes from the run it is written from; the document names
the command and the seed. The discussion is left to a human: the generator
writes a marked placeholder section, and keeps whatever a previous version of
the file had between the markers.
"""

from __future__ import annotations

import math
from pathlib import Path

from .report import PAPER_TABLES, REFERENCE, map_targets, taut_share_text, versus_ptr

__all__ = ["DISCUSSION_BEGIN", "DISCUSSION_END", "format_markdown", "write_markdown"]

DISCUSSION_BEGIN = "<!-- discussion: written by a human; `ptr-ompl bench --markdown` keeps this section -->"
DISCUSSION_END = "<!-- end of discussion -->"
_PLACEHOLDER = "*To be written: what these numbers show, where PTR wins and loses, and why.*"


def _f(value, spec):
    return format(value, spec) if isinstance(value, (int, float)) and math.isfinite(value) else "-"


def _pct(value):
    return f"{100 * value:.0f}%" if isinstance(value, float) and math.isfinite(value) else "-"


def _paper_rows(name, entry):
    rrt, ptr = entry["methods"]["RRT"], entry["methods"].get("PTR")
    units = entry.get("units", "px")
    paper = PAPER_TABLES.get(name)
    rows = ["| | RRT (ours) | RRT + PTR (ours) | RRT (paper) | RRT + PTR (paper) |", "|---|---:|---:|---:|---:|"]
    if ptr is None or not ptr["trials"]:
        return rows + [f"| Path length ({units}) | {_f(rrt['length_mean'], '.0f')} (100%) | - | - | - |"]
    length_share = 100 * ptr["length_mean"] / rrt["length_mean"]
    combined = entry["rrt_plus_ptr_time_ms_mean"]
    time_share = 100 * combined / rrt["time_ms_mean"]
    if paper is not None:
        p_length = f"{paper['rrt_length']:.0f} (100%) | {paper['ptr_length']:.0f} " \
                   f"({100 * paper['ptr_length'] / paper['rrt_length']:.0f}%)"
        p_time = f"{paper['rrt_time_ms']:.0f} (100%) | {paper['ptr_time_ms']:.0f} " \
                 f"({100 * paper['ptr_time_ms'] / paper['rrt_time_ms']:.0f}%)"
    else:
        p_length = p_time = "- | -"
    rows.append(f"| Path length ({units}) | {rrt['length_mean']:.0f} (100%) | {ptr['length_mean']:.0f} "
                f"({length_share:.0f}%) | {p_length} |")
    rows.append(f"| Planning time (ms) | {rrt['time_ms_mean']:.1f} (100%) | {combined:.1f} ({time_share:.0f}%) "
                f"| {p_time} |")
    return rows


def _deltas(config):
    units = config.get("map_units", {})
    return ", ".join(f"{k} OMPL's default" if v is None else f"{k} {v:g} {units.get(k, 'px')}"
                     for k, v in config["rope_delta_px"].items())


def _robot_lines(config):
    """The robot's paragraph: its kind and space, perturbPath's step, and what does not apply to it."""
    if not config.get("robot"):
        return ["", "`perturbPath(path, stepSize)` gets the planner's range (the map's step) as its step: OMPL's "
                "own `simplify` never calls it, so OMPL gives it none."]
    lines = ["", f"Robot: `--robot {config['robot']}`; state space {config.get('state_space')}; states tested "
             "exactly by the scene, motions by OMPL's `DiscreteMotionValidator`; the exact check of a result is the "
             f"scene's test re-run at resolution / 100. {config.get('perturb_step', '')}."
             + (f" Here {config['length_bounds']}." if config.get("length_bounds") else "")]
    if config.get("not_applicable"):
        lines += ["", "What does not apply to this robot:", ""]
        lines += [f"* {item}" for item in config["not_applicable"]]
    if config.get("skipped_maps"):
        lines += ["", "Maps skipped (no valid start and goal for this robot):", ""]
        lines += [f"* {name}: {reason}" for name, reason in config["skipped_maps"].items()]
    return lines


def _method_rows(entry):
    rows = [f"| method | length ({entry.get('units', 'px')}) | sd | % RRT | % optimum | gap to taut string | below taut | "
            "time median (ms) | time mean (ms) | time / RRT (median) | states | motion checks | valid | "
            "validity calls | time in the checker, median (ms) | own time per validity call, median (us) | "
            "cache hits | valid (own checker) | collides at 10x | vs PTR |",
            "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
    ptr = entry["methods"].get("PTR")
    for name, s in entry["methods"].items():
        if not s["trials"]:
            why = f"not run: {s.get('skip_reason', '')}" if s.get("skipped") else f"no result ({s['errors']} errors)"
            rows.append(f"| {name} | {why} |" + " |" * 18)
            continue
        rows.append(
            f"| {'RRT (planning)' if name == 'RRT' else name} | {s['length_mean']:.1f} | {s['length_std']:.1f} "
            f"| {s['length_pct_rrt']:.1f} | {_f(s['length_pct_optimal'], '.1f')} "
            f"| {_f(s['homotopic_gap_pct_mean'], '+.1f')}% "
            f"| {_pct(s['below_homotopic_fraction'])} | {s['time_ms_median']:.2f} | {s['time_ms_mean']:.2f} "
            f"| {s['time_ratio_median']:.3f} | {s['states_mean']:.1f} | {_f(s['motion_checks_mean'], '.1f')} "
            f"| {100 * s['valid_exact_fraction']:.0f}% | {_f(s.get('validity_calls_mean'), '.1f')} "
            f"| {_f(s.get('checker_ms_median'), '.2f')} | {_f(s.get('own_us_per_call_median'), '.2f')} "
            f"| {_f(s.get('cache_hits_mean'), '.1f')} "
            f"| {_pct(s.get('valid_own_fraction'))} | {_pct(s.get('collides_10x_fraction'))} "
            f"| {'' if name == 'RRT' else versus_ptr(s, ptr)} |")
    return rows


def _versus_rows(entry, reference=REFERENCE):
    found = [(name, s["versus_" + reference]) for name, s in entry["methods"].items()
             if s.get("versus_" + reference)]
    if not found:
        return []
    rows = ["", f"Per trial against {reference}, on the same raw path (what one user gets, not the mean): the "
            "length ratio's mean, 95th percentile and maximum, the trial of the maximum, and the median per-trial "
            "ratio of validity calls and of time:", "",
            f"| method | trials | length / {reference}, mean | p95 | max | worst trial | calls / {reference}, median "
            f"| time / {reference}, median |", "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for name, v in found:
        rows.append(f"| {name} | {v['trials']} | {_f(v['length_ratio_mean'], '.3f')} | {_f(v['length_ratio_p95'], '.3f')} "
                    f"| {_f(v['length_ratio_max'], '.3f')} | {v['worst_trial']} | {_f(v['calls_ratio_median'], '.2f')} "
                    f"| {_f(v['time_ratio_median'], '.2f')} |")
    return rows


def _target_rows(result):
    rows = ["| map | PTR time / RRT time (median / median) | checks per waypoint | PTR length / RRT length |",
            "|---|---:|---:|---:|"]
    for name, entry in result["maps"].items():
        targets = map_targets(entry)
        if not targets:
            continue
        cells = []
        for key, scale, spec in (("time_share", 100, ".1f"), ("checks_per_waypoint", 1, ".2f"),
                                 ("length_share", 100, ".1f")):
            value, limit, met = targets[key]
            unit = "%" if scale == 100 else ""
            cells.append(f"{value * scale:{spec}}{unit} (<= {limit * scale:g}{unit}: {'met' if met else 'NOT met'})")
        rows.append(f"| {name} | " + " | ".join(cells) + " |")
    return rows


def format_markdown(result, *, command, discussion=None):
    """The results document as Markdown text."""
    config = result["config"]
    lines = [
        "# Benchmark results" + (f": robot {config['robot']}" if config.get("robot") else ""),
        "",
        "Generated by",
        "",
        "```",
        command,
        "```",
        "",
        f"{config['trials']} trials per map, seed {config['seed']} (trial k uses seed {config['seed']} + k; "
        f"OMPL is seeded with that + 1), {config['jobs']} job(s), wall time {config['wall_time_s']:.0f} s, "
        f"ptr_ompl {config['ptr_ompl_version']}, OMPL {config['ompl_version']}, Python {config['python']}, "
        f"{config['platform']}.",
        "",
        f"Setup: {config['planner']}; checker {config.get('checker', 'exact')}"
        + (f" at resolution {config['resolution']:g}" if config.get("resolution") is not None else "")
        + (f", robot `{config['robot']}` in {config.get('state_space')}" if config.get("robot") else "")
        + f"; time limit {config['time_limit']:g} s per trial (an approximate "
        "solution is a failure and never averaged in). Every post-processor gets its own copy of the same raw "
        f"path. ropeShortcutPath delta: {config['rope_delta']} "
        f"({_deltas(config)}); simplify budget "
        f"{config['simplify_time']:g} s. Times are the method's own time (RRT: planning time) on a shared "
        "machine; lengths and paths are reproducible from the seed, times are not.",
        "",
        "Parameters of OMPL's methods. `ropeShortcutPath(path, delta)` cuts the path into pieces of length "
        "`delta`, in the state space's absolute units (OMPL's default 1.0 would be 1 px on the polygon maps), and then tries "
        "to connect every piece to every later one, so its cost grows about with (path length / delta)^2; "
        "half the map's step keeps a 100-trial run within minutes. The cost of another delta is measured by "
        "`ptr-ompl bench --methods ropeShortcutPath --trials 3 --rope-delta 5`. `simplify(path, maxTime)` "
        "gets a budget of about PTR's own time per path; OMPL always completes its first round "
        "(`atLeastOnce`), so this measures one round of OMPL's combined simplifier, while `simplifyMax` "
        "(what `SimpleSetup.simplifySolution()` calls) runs it to convergence (`--simplify-time` changes "
        "the budget).",
        *_robot_lines(config),
        "",
        "## PTR's targets",
        "",
        *_target_rows(result),
        "",
        "Checks per waypoint count PTR's own segment tests; validating the input path adds one per segment "
        "(see the method tables).",
    ]
    for name, entry in result["maps"].items():
        lines += [
            "",
            f"## {name}",
            "",
            f"{entry['trials']} trials, {entry['failures']} failure(s); exact optimum "
            f"{_f(entry['optimal_length'], '.1f')} {entry.get('units', 'px')}; mean taut string of the raw paths "
            f"{_f(entry['homotopic_length_mean'], '.1f')} {entry.get('units', 'px')}{taut_share_text(entry)}.",
            "",
            "The paper's table (means; the RRT + PTR time includes RRT's planning time, as in the paper):",
            "",
            *_paper_rows(name, entry),
            "",
            *_method_rows(entry),
            *_versus_rows(entry),
        ]
    lines += ["", "## Discussion", "", DISCUSSION_BEGIN, discussion if discussion else _PLACEHOLDER, DISCUSSION_END,
              ""]
    return "\n".join(lines)


def _kept_discussion(path):
    if not path.is_file():
        return None
    text = path.read_text(encoding="utf-8")
    if DISCUSSION_BEGIN not in text or DISCUSSION_END not in text:
        return None
    kept = text.split(DISCUSSION_BEGIN, 1)[1].split(DISCUSSION_END, 1)[0].strip()
    return kept or None


def write_markdown(result, filename, *, command):
    """Write the results document, keeping the discussion section of an existing file."""
    path = Path(filename)
    text = format_markdown(result, command=command, discussion=_kept_discussion(path))
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return path
