"""The benchmark in OMPL's benchmark log format, for ``ompl_benchmark_statistics`` and Planner Arena.

``ot.Benchmark`` drops properties written from Python (OMPL-NOTES), so the log
is written here, following the grammar in OMPL's ``doc/markdown/benchmark.md``.
A log holds one experiment, so each map gets its own file. Each "planner" is
the planner followed by one post-processor (``geometric_RRT+PTR``, ...; plain
``geometric_RRT`` is the raw path; ``--planner`` changes the first part), with OMPL's property names: ``time`` is
RRT's planning time, ``simplification time`` the post-processor's own time,
``simplified solution length`` its result, ``correct solution`` and ``simplified correct solution``
the exact check (:class:`~ptr_ompl.benchmark.records.PathRecord`'s ``valid_exact``; the other
properties are its fields under OMPL-style names); a motion check count the run cannot reach (OMPL's
discrete validator) is left empty. Build the database with::

    ompl_benchmark_statistics bench.map1.log bench.map2.log -d bench.db
"""

from __future__ import annotations

import datetime
import platform
import socket
from pathlib import Path

from .records import PLANNER_STATUS_NAMES

__all__ = ["log_paths", "write_ompl_logs", "format_ompl_log"]

_MEMORY_LIMIT_MB = 0.0       # not enforced by this benchmark

_RUN_PROPERTIES = (
    ("time", "REAL"),
    ("solved", "BOOLEAN"),
    ("approximate solution", "BOOLEAN"),
    ("status", "ENUM"),
    ("solution length", "REAL"),
    ("solution segments", "INTEGER"),
    ("correct solution", "BOOLEAN"),
    ("graph states", "INTEGER"),
    ("planning motion checks", "INTEGER"),
    ("planning validity calls", "INTEGER"),
    ("taut string length", "REAL"),
    ("seed", "INTEGER"),
)
_SIMPLIFIED_PROPERTIES = (
    ("simplification time", "REAL"),
    ("simplified solution length", "REAL"),
    ("simplified solution segments", "INTEGER"),
    ("simplified correct solution", "BOOLEAN"),
    ("simplification motion checks", "INTEGER"),
    ("simplification validity calls", "INTEGER"),
    ("simplified solution valid own checker", "BOOLEAN"),
    ("simplified solution collides 10x", "BOOLEAN"),
)


def log_paths(filename, names):
    """Where each map's log goes: ``filename`` itself for one map, else ``stem.<map>.suffix``."""
    path = Path(filename)
    if len(names) == 1:
        return {names[0]: path}
    return {name: path.with_name(f"{path.stem}.{name}{path.suffix or '.log'}") for name in names}


def _value(value, kind):
    if value is None:
        return ""
    if kind == "BOOLEAN":
        return "1" if value else "0"
    if kind in ("INTEGER", "ENUM"):
        return str(int(value))
    value = float(value)
    return repr(value) if value == value else "nan"


def _run_row(run, method):
    """One run's line: the planner's properties, and ``method``'s (None: the planner's own line)."""
    raw = run.raw
    has_path = raw.states > 0
    values = [
        raw.time_ms / 1000.0, run.solved or run.approximate, run.approximate, run.status,
        raw.length if has_path else None, raw.states - 1 if has_path else None,
        raw.valid_exact if has_path else None, run.graph_states, raw.motion_checks, raw.validity_calls,
        run.homotopic_length if run.solved else None, run.seed,
    ]
    kinds = [kind for _, kind in _RUN_PROPERTIES]
    if method is not None:
        record = run.path_record(method)     # None: not solved, or the method raised or was skipped
        if record is None:
            values += [None] * len(_SIMPLIFIED_PROPERTIES)
        else:
            values += [record.time_ms / 1000.0, record.length, record.states - 1, record.valid_exact,
                       record.motion_checks, record.validity_calls, record.valid_own, record.collides_10x]
        kinds += [kind for _, kind in _SIMPLIFIED_PROPERTIES]
    return "".join(f"{_value(v, k)}; " for v, k in zip(values, kinds))


def _planner_settings(config, name, method):
    step = config.get("planner_ranges", config["map_steps"]).get(name)
    settings = [f"range = {step:g} (where the planner has one)" if step is not None else "range = OMPL's default",
                "other parameters: OMPL defaults", f"checker = {config.get('checker', 'exact')}"]
    if config.get("resolution") is not None:
        settings.append(f"resolution = {config['resolution']:g}")
    if config.get("robot"):
        settings.append(f"robot = {config['robot']} in {config.get('state_space')}")
    if method is not None:
        settings.append(f"post_processor = {method}")
        if method == "ropeShortcutPath":
            delta = config["rope_delta_px"][name]
            settings.append(f"delta = {delta:g}" if delta is not None else "delta = OMPL's default")
        if method == "simplify":
            settings.append(f"maxTime = {config['simplify_time']:g}")
        if method == "perturbPath":
            settings.append(f"stepSize = the planner's range ({step:g})" if step is not None else
                            "stepSize = OMPL's default range (a fifth of the space's maximum extent)")
    return settings


def _setup_text(name, entry, config):
    return "\n".join([
        (f"robot {config['robot']} in its own world (no map)" if config.get("robot") and entry.get("map") is None
         else f"map {name} ({config['map_files'].get(name) or 'built in Python'})"),
        f"planner: {config['planner']}",
        f"state space: {config.get('state_space', 'R^2')}; checker {config.get('checker', 'exact')}"
        + (f" at resolution {config['resolution']:g}" if config.get("resolution") is not None else ""),
        f"seeding: {config['seeding']}",
        f"optimal length: {entry['optimal_length']!r}",
        f"time limit: {config['time_limit']:g} s; failures (no exact solution): {entry['failures']}",
    ])


def format_ompl_log(name, entry, config, *, started=None):
    """One map's result as the text of an OMPL benchmark log."""
    started = started or datetime.datetime.now()
    runs = entry["runs"]
    methods = [m for m in config["methods"] if m != "RRT"]
    lines = [
        f"OMPL version {config['ompl_version']}",
        f"Experiment ptr-ompl bench {name}",
        "2 experiment properties",
        f"optimal_length REAL = {entry['optimal_length']!r}",
        f"trials INTEGER = {entry['trials']}",
        f"Running on {socket.gethostname() or 'unknown'}",
        f"Starting at {started:%Y-%b-%d %H:%M:%S}",
        "<<<|", _setup_text(name, entry, config), "|>>>",
        "<<<|", platform.processor() or platform.machine(), "|>>>",
        f"{config['seed']} is the random seed",
        f"{config['time_limit']!r} seconds per run",
        f"{_MEMORY_LIMIT_MB!r} MB per run",
        f"{len(runs)} runs per planner",
        f"{config['wall_time_s']!r} seconds spent to collect the data",
        "1 enum type",
        "status|" + "|".join(PLANNER_STATUS_NAMES),
        f"{1 + len(methods)} planners",
    ]
    for method in [None, *methods]:
        planner = f"geometric_{config.get('planner_name', 'RRT')}"
        lines.append(planner if method is None else f"{planner}+{method}")
        settings = _planner_settings(config, name, method)
        lines.append(f"{len(settings)} common properties")
        lines += settings
        properties = list(_RUN_PROPERTIES) + (list(_SIMPLIFIED_PROPERTIES) if method is not None else [])
        lines.append(f"{len(properties)} properties for each run")
        lines += [f"{prop} {kind}" for prop, kind in properties]
        lines.append(f"{len(runs)} runs")
        lines += [_run_row(run, method) for run in runs]
        lines.append(".")
    return "\n".join(lines) + "\n"


def write_ompl_logs(result, filename):
    """Write one OMPL benchmark log per map of ``result``; the paths written."""
    names = list(result["maps"])
    paths = log_paths(filename, names)
    for name in names:
        paths[name].parent.mkdir(parents=True, exist_ok=True)
        paths[name].write_text(format_ompl_log(name, result["maps"][name], result["config"]), encoding="utf-8")
    return [paths[name] for name in names]
