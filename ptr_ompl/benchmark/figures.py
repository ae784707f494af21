"""Benchmark figures: the paper's Figures 5-8 (one trial's RRT and PTR paths), length against time, against
validity calls and against the check budget. Methods are told apart by colour and marker and named in a
legend beside the axes: labels written at the points overlapped on every map.

matplotlib (Agg, no pyplot state) is imported inside the functions, as in
:mod:`ptr_ompl.plotting`.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["write_figures", "save_paths_figure", "save_scatter_figure", "save_calls_figure", "save_budget_figure"]

_PANEL_SIZE = (5.0, 5.0)
_SCATTER_SIZE = (9.0, 5.0)       # wide: the legend sits beside the axes
_DPI = 120
_RAW_STYLE = {"color": "#d62728", "linewidth": 1.2}
_PTR_STYLE = {"color": "#1f77b4", "linewidth": 2.0}
_FAINT_STYLE = {"color": "#d62728", "linewidth": 0.8, "alpha": 0.35}


def _figure_trial(entry):
    """The first solved trial (a TrialRecord) with its waypoints kept, or None."""
    for run in entry.get("runs", []):
        if run.solved and run.paths:
            return run
    return None


def save_paths_figure(world, run, filename, *, name, units=None):
    """Two panels like the paper's figures: (a) RRT's raw path, (b) PTR's path over it.

    ``run`` is a :class:`~ptr_ompl.benchmark.records.TrialRecord` with its ``paths`` kept. ``units``
    names the unit of the lengths in the legend (default: the map's); a robot's path is drawn by
    its scene's points (a car's centre, an arm's tip) while its length is in its own space (rad for an arm).
    """
    units = world.units if units is None else units
    from matplotlib.figure import Figure

    from ..plotting import plot_map, plot_path

    paths = run.paths
    figure = Figure(figsize=(2 * _PANEL_SIZE[0], _PANEL_SIZE[1]))
    left, right = figure.subplots(1, 2)
    plot_map(world, left)
    plot_path(paths["raw"], left, label=f"RRT {run.raw.length:.4g} {units}", **_RAW_STYLE)
    left.set_title(f"(a) RRT, trial {run.trial}")
    plot_map(world, right)
    plot_path(paths["raw"], right, label="RRT", **_FAINT_STYLE)
    ptr = run.path_record("PTR")
    if ptr is not None and paths.get("PTR") is not None:
        plot_path(paths["PTR"], right, label=f"PTR {ptr.length:.4g} {units}", **_PTR_STYLE)
    right.set_title("(b) RRT + PTR")
    for ax in (left, right):
        ax.legend(loc="best", fontsize=8, framealpha=0.9)
    figure.suptitle(f"{name}: seed {run.seed}")
    figure.tight_layout()
    figure.savefig(filename, dpi=_DPI)
    return Path(filename)


_MARKERS = ("s", "*", "o", "v", "^", "<", ">", "D", "P", "X", "h", "p", "d", "8", "H")


def _styles(methods):
    """A colour and marker per method, the same in every figure of a run (tab20: up to 20 methods)."""
    from matplotlib import colormaps

    colours = colormaps["tab20"].colors
    return {m: {"color": colours[k % len(colours)], "marker": _MARKERS[k % len(_MARKERS)]}
            for k, m in enumerate(methods)}


def _method_label(method, planner):
    return f"{planner} (planning)" if method == "RRT" else method


def _scatter_by_method(ax, points, planner):
    """One marker per method, named in a legend beside the axes (text labels at the points overlap)."""
    styles = _styles(list(points))
    for method, (x, y) in points.items():
        style = styles[method]
        ax.scatter([x], [y], s=140 if method == "PTR" else 60, zorder=3, edgecolors="k", linewidths=0.5,
                   label=_method_label(method, planner), **style)


def _finish(figure, ax, filename):
    handles, labels = ax.get_legend_handles_labels()
    ax.legend(handles, labels, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, framealpha=0.9,
              borderaxespad=0.0)
    ax.grid(True, which="both", linewidth=0.3)
    figure.tight_layout()
    figure.savefig(filename, dpi=_DPI)
    return Path(filename)


def _reference_lines(ax, entry):
    optimum = entry.get("optimal_length")
    if optimum is not None and optimum == optimum:     # NaN (or null from --json): a robot's space has none
        ax.axhline(optimum, color="k", linestyle="--", linewidth=0.8, label="exact optimum")
    taut = entry.get("homotopic_length_mean")
    if taut is not None and taut == taut:      # NaN (or null, read back from --json): no taut string
        ax.axhline(taut, color="grey", linestyle=":", linewidth=0.8, label="mean taut string of the raw paths")


def save_scatter_figure(entry, filename, *, name, planner="RRT"):
    """Every method's mean length against its median time (log scale), the planner's time included."""
    from matplotlib.figure import Figure

    figure = Figure(figsize=_SCATTER_SIZE)
    ax = figure.add_subplot()
    points = {m: (max(s["time_ms_median"], 1e-3), s["length_mean"]) for m, s in entry["methods"].items()
              if s["trials"]}
    _scatter_by_method(ax, points, planner)
    _reference_lines(ax, entry)
    ax.set_xscale("log")
    ax.set_xlabel(f"median time per path (ms, log scale; {planner}: planning time)")
    ax.set_ylabel(f"mean path length ({entry.get('units', 'px')})")
    ax.set_title(f"{name}: {entry['trials'] - entry['failures']} solved trials")
    return _finish(figure, ax, filename)


def save_calls_figure(entry, filename, *, name, planner="RRT", checker="exact"):
    """Every method's mean length against its mean state-validity calls (log scale): what a user's checker pays."""
    from matplotlib.figure import Figure

    figure = Figure(figsize=_SCATTER_SIZE)
    ax = figure.add_subplot()
    points = {m: (max(s.get("validity_calls_mean", 0.0), 0.5), s["length_mean"])
              for m, s in entry["methods"].items() if s["trials"] and s.get("validity_calls_mean") == s.get(
                  "validity_calls_mean")}
    _scatter_by_method(ax, points, planner)
    _reference_lines(ax, entry)
    ax.set_xscale("log")
    ax.set_xlabel("mean state-validity calls per path (log scale; 0 drawn at 0.5)")
    ax.set_ylabel(f"mean path length ({entry.get('units', 'px')})")
    ax.set_title(f"{name}, --checker {checker}: length against validity calls")
    return _finish(figure, ax, filename)


def _budget_lines(ax, budget, styles, x_of):
    """One line per post-processor through its sweep's points ``(x_of(key, summary), mean length)``."""
    for method, sweep in budget.items():
        points = sorted((x_of(key, s), s["length_mean"]) for key, s in sweep.items() if s["trials"])
        ax.plot([x for x, _ in points], [y for _, y in points], linewidth=1.2, label=method,
                **styles.get(method, {}))


def save_budget_figure(entry, filename, *, name):
    """Mean length against the ``max_checks`` budget (left) and against the validity calls spent (right).

    One line per post-processor, the unlimited run at the right end of the left panel. The left
    panel's unit is each method's own (motion checks; TautDropIn: validity calls); the right one
    puts every method in the same unit, what the user's checker paid.
    """
    from matplotlib.figure import Figure

    figure = Figure(figsize=(_SCATTER_SIZE[0] + 4.0, _SCATTER_SIZE[1]))
    left, right = figure.subplots(1, 2, sharey=True)
    budget = entry.get("budget") or {}
    styles = _styles(list(entry["methods"]))
    finite = sorted({int(k) for sweep in budget.values() for k in sweep if k != "none"})
    unlimited_x = (finite[-1] * 4.0) if finite else 1.0      # apart from the last tick's label
    _budget_lines(left, budget, styles, lambda key, s: unlimited_x if key == "none" else int(key))
    _budget_lines(right, budget, styles, lambda key, s: max(s["validity_calls_mean"], 0.5))
    for ax in (left, right):
        _reference_lines(ax, entry)
        ax.set_xscale("log")
        ax.grid(True, which="both", linewidth=0.3)
    if not budget:
        left.text(0.5, 0.5, "no selected post-processor takes max_checks yet", transform=left.transAxes,
                  ha="center", va="center")
    if finite:
        left.set_xticks([*finite, unlimited_x], [*map(str, finite), "unlimited"])
    left.set_xlabel("max_checks budget (log scale)\nmotion checks; TautDropIn: validity calls")
    right.set_xlabel("mean state-validity calls spent (log scale)\nthe input's validation included")
    left.set_ylabel(f"mean path length ({entry.get('units', 'px')})")
    left.set_title("(a) length against the budget")
    right.set_title("(b) the same runs against what the checker paid")
    figure.suptitle(f"{name}: length against the check budget")
    return _finish(figure, right, filename)


def write_figures(result, directory):
    """Per map: ``<map>_paths.png`` (needs the run's kept paths), ``<map>_scatter.png`` (length against time),
    ``<map>_calls.png`` (length against validity calls) and, with a budget sweep, ``<map>_budget.png``."""
    from ..maps import PolygonMap

    planner = result["config"].get("planner_name", "RRT")
    checker = result["config"].get("checker", "exact")
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    written = []
    for name, entry in result["maps"].items():
        run = _figure_trial(entry)
        if run is not None and entry.get("map") is not None:
            world = PolygonMap.from_dict(entry["map"], source=name)
            written.append(save_paths_figure(world, run, directory / f"{name}_paths.png", name=name,
                                             units=entry.get("units")))
        written.append(save_scatter_figure(entry, directory / f"{name}_scatter.png", name=name, planner=planner))
        written.append(save_calls_figure(entry, directory / f"{name}_calls.png", name=name, planner=planner,
                                         checker=checker))
        if "budget" in entry:
            written.append(save_budget_figure(entry, directory / f"{name}_budget.png", name=name))
    return written
