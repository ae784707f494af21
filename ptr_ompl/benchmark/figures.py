"""Benchmark figures: the paper's Figures 5-8 (one trial's RRT and PTR paths) and a length/time scatter.

matplotlib (Agg, no pyplot state) is imported inside the functions, as in
:mod:`ptr_ompl.plotting`.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["write_figures", "save_paths_figure", "save_scatter_figure"]

_PANEL_SIZE = (5.0, 5.0)
_SCATTER_SIZE = (7.0, 5.0)
_DPI = 120
_RAW_STYLE = {"color": "#d62728", "linewidth": 1.2}
_PTR_STYLE = {"color": "#1f77b4", "linewidth": 2.0}
_FAINT_STYLE = {"color": "#d62728", "linewidth": 0.8, "alpha": 0.35}


def _figure_trial(entry):
    """The first solved trial with its waypoints kept, or None."""
    for run in entry.get("runs", []):
        if run["solved"] and run.get("paths"):
            return run
    return None


def save_paths_figure(world, run, filename, *, name):
    """Two panels like the paper's figures: (a) RRT's raw path, (b) PTR's path over it."""
    from matplotlib.figure import Figure

    from ..plotting import plot_map, plot_path

    paths = run["paths"]
    figure = Figure(figsize=(2 * _PANEL_SIZE[0], _PANEL_SIZE[1]))
    left, right = figure.subplots(1, 2)
    rrt_length = run["RRT"]["length"]
    plot_map(world, left)
    plot_path(paths["RRT"], left, label=f"RRT {rrt_length:.0f} px", **_RAW_STYLE)
    left.set_title(f"(a) RRT, trial {run['trial']}")
    plot_map(world, right)
    plot_path(paths["RRT"], right, label="RRT", **_FAINT_STYLE)
    if paths.get("PTR") is not None:
        plot_path(paths["PTR"], right, label=f"PTR {run['methods']['PTR']['length']:.0f} px", **_PTR_STYLE)
    right.set_title("(b) RRT + PTR")
    for ax in (left, right):
        ax.legend(loc="best", fontsize=8, framealpha=0.9)
    figure.suptitle(f"{name}: seed {run['seed']}")
    figure.tight_layout()
    figure.savefig(filename, dpi=_DPI)
    return Path(filename)


def save_scatter_figure(entry, filename, *, name):
    """Every method's mean length against its median time (log scale), RRT's planning time included."""
    from matplotlib.figure import Figure

    figure = Figure(figsize=_SCATTER_SIZE)
    ax = figure.add_subplot()
    for method, summary in entry["methods"].items():
        if not summary["trials"]:
            continue
        x, y = max(summary["time_ms_median"], 1e-3), summary["length_mean"]
        marker = "s" if method == "RRT" else ("*" if method == "PTR" else "o")
        ax.scatter([x], [y], marker=marker, s=120 if method == "PTR" else 50, zorder=3)
        ax.annotate("RRT (planning)" if method == "RRT" else method, (x, y), textcoords="offset points",
                    xytext=(5, 4), fontsize=8)
    ax.axhline(entry["optimal_length"], color="k", linestyle="--", linewidth=0.8, label="exact optimum")
    ax.axhline(entry["homotopic_length_mean"], color="grey", linestyle=":", linewidth=0.8,
               label="mean taut string of the raw paths")
    ax.set_xscale("log")
    ax.set_xlabel("median time per path (ms, log scale; RRT: planning time)")
    ax.set_ylabel("mean path length (px)")
    ax.set_title(f"{name}: {entry['trials'] - entry['failures']} solved trials")
    ax.legend(loc="best", fontsize=8)
    ax.grid(True, which="both", linewidth=0.3)
    figure.tight_layout()
    figure.savefig(filename, dpi=_DPI)
    return Path(filename)


def write_figures(result, directory):
    """Per map: ``<map>_paths.png`` (needs the run's kept paths) and ``<map>_scatter.png``; the files written."""
    from ..maps import PolygonMap

    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    written = []
    for name, entry in result["maps"].items():
        run = _figure_trial(entry)
        if run is not None and "map" in entry:
            world = PolygonMap.from_dict(entry["map"], source=name)
            written.append(save_paths_figure(world, run, directory / f"{name}_paths.png", name=name))
        written.append(save_scatter_figure(entry, directory / f"{name}_scatter.png", name=name))
    return written
