"""Pictures of polygon maps and paths (matplotlib, imported only inside the functions).

The core of ptr_ompl never imports matplotlib; this module does so lazily, so
``import ptr_ompl.plotting`` works without it and only drawing needs it. The
functions draw on a given ``ax`` (or a new figure's axes), never touch pyplot's
global state when saving, and return the artists they made.

Run ``python -m ptr_ompl.plotting --out docs/figures`` to write one PNG per
bundled map (``map1.png`` .. ``map4.png``, and ``workcell.png`` for the planar arm's map).
"""

from __future__ import annotations

import argparse
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import ParameterError
from .maps import PolygonMap, bundled_map_names, load_map

if TYPE_CHECKING:      # matplotlib and OMPL load only when a function needs them
    from matplotlib.axes import Axes
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    from matplotlib.text import Text
    from ompl import geometric as og

__all__ = [
    "MapArtists",
    "plot_map",
    "plot_path",
    "save_map_figure",
    "main",
]

# The paper's figures: white free space, black obstacles with a yellow border,
# a green start circle "S" and a purple goal circle "G".
FREE_COLOR = "white"
OBSTACLE_FACE = "#1f1f1f"
OBSTACLE_EDGE = "#e0b000"
START_COLOR = "#2ca02c"
GOAL_COLOR = "#8e44ad"
MARKER_RADIUS_FRACTION = 0.02   # start/goal circle radius as a fraction of the larger map side
PATH_COLORS = ("#d62728", "#1f77b4", "#ff7f0e", "#17becf", "#e377c2", "#7f7f7f")
DEFAULT_FIGSIZE = (5.0, 5.0)
DEFAULT_DPI = 120


class MapArtists(NamedTuple):
    """The artists :func:`plot_map` adds: one per map element, so callers can restyle them."""

    free: Patch
    """The map rectangle (a ``Rectangle`` patch) drawn as free space."""
    obstacles: list[Patch]
    """One ``Polygon`` patch per obstacle, in the map's order."""
    start: Patch
    """The start circle (a ``Circle`` patch)."""
    goal: Patch
    """The goal circle (a ``Circle`` patch)."""
    labels: list[Text]
    """The ``Text`` artists "S" and "G"."""


def _axes(ax: Axes | None) -> Axes:
    if ax is not None:
        return ax
    from matplotlib.figure import Figure  # a bare Figure: no pyplot, no GUI backend needed

    return Figure(figsize=DEFAULT_FIGSIZE).add_subplot()


def plot_map(world: PolygonMap, ax: Axes | None = None) -> MapArtists:
    """Draw a :class:`~ptr_ompl.maps.polygon_map.PolygonMap`: free space, obstacles, start and goal.

    Parameters
    ----------
    world : PolygonMap
        The map to draw.
    ax : matplotlib.axes.Axes or None
        Axes to draw on; a new figure's axes when None (reach it through
        ``artists.free.axes``).

    Returns
    -------
    MapArtists
        The free-space rectangle, the obstacle patches, the start and goal
        circles and their "S"/"G" labels.

    Notes
    -----
    The axes get an equal aspect ratio and the map bounds as limits, with y
    pointing up as in the map's coordinates.
    """
    if not isinstance(world, PolygonMap):
        raise ParameterError(f"plot_map needs a PolygonMap, not {type(world).__name__}")
    from matplotlib.patches import Circle, Polygon, Rectangle

    ax = _axes(ax)
    xmin, ymin, xmax, ymax = world.bounds
    free = ax.add_patch(Rectangle((xmin, ymin), world.width, world.height, facecolor=FREE_COLOR,
                                  edgecolor="black", linewidth=1.0, zorder=0))
    obstacles = [
        ax.add_patch(Polygon(np.asarray(polygon.exterior.coords), closed=True, facecolor=OBSTACLE_FACE,
                             edgecolor=OBSTACLE_EDGE, linewidth=1.2, zorder=1))
        for polygon in world.obstacles
    ]
    radius = MARKER_RADIUS_FRACTION * max(world.width, world.height)
    circles, labels = [], []
    for point, color, letter in ((world.start, START_COLOR, "S"), (world.goal, GOAL_COLOR, "G")):
        circles.append(ax.add_patch(Circle(point, radius, facecolor=color, edgecolor="black",
                                           linewidth=0.8, zorder=4)))
        labels.append(ax.text(point[0], point[1], letter, color="white", fontsize=8, fontweight="bold",
                              ha="center", va="center", zorder=5))
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, ymax)
    ax.set_aspect("equal")
    return MapArtists(free, obstacles, circles[0], circles[1], labels)


def _points(points: ArrayLike | og.PathGeometric) -> NDArray[np.float64]:
    """An ``(n, 2)`` float array from points or an ``og.PathGeometric``; raise on anything else."""
    if hasattr(points, "getStates"):
        from .adapters import path_to_array  # OMPL only when an OMPL path is given

        points = path_to_array(cast("og.PathGeometric", points))
    try:
        xy = np.asarray(points, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(f"points {points!r} must be an (n, 2) array of numbers") from None
    if xy.ndim != 2 or xy.shape[1] != 2 or len(xy) == 0:
        raise ParameterError(f"points must be an (n, 2) array with n >= 1, not shape {xy.shape}")
    if not np.isfinite(xy).all():
        raise ParameterError("points must be finite; a path with NaN or infinite coordinates cannot be drawn")
    return xy


def plot_path(points: ArrayLike | og.PathGeometric, ax: Axes | None = None, *, label: str | None = None,
              **style: Any) -> Line2D:
    """Draw a path as a polyline with a marker at every waypoint.

    Parameters
    ----------
    points : array_like of shape (n, 2) or og.PathGeometric
        The waypoints, in order.
    ax : matplotlib.axes.Axes or None
        Axes to draw on; a new figure's axes when None.
    label : str or None, keyword-only
        Legend label.
    **style
        Passed to ``Axes.plot`` and override the defaults (``color``,
        ``linewidth``, ``marker``, ``markersize``, ...).

    Returns
    -------
    matplotlib.lines.Line2D
        The path's line.

    Raises
    ------
    ParameterError
        When ``points`` is not a non-empty, finite ``(n, 2)`` array.
    """
    xy = _points(points)
    ax = _axes(ax)
    options: dict[str, Any] = {"linewidth": 1.6, "marker": "o", "markersize": 3.0, "zorder": 3}
    options.update(style)
    (line,) = ax.plot(xy[:, 0], xy[:, 1], label=label, **options)
    return line


def save_map_figure(world: PolygonMap, filename: str | os.PathLike[str], *,
                    paths: Mapping[str, ArrayLike | og.PathGeometric] | None = None,
                    title: str | None = None) -> Path:
    """Write a picture of ``world`` (and optionally some paths over it) to an image file.

    Parameters
    ----------
    world : PolygonMap
        The map to draw.
    filename : str or pathlib.Path
        Output file; the format follows the suffix (``.png``, ``.svg``, ``.pdf``, ...).
        Missing parent directories are created.
    paths : dict of str to array_like, optional, keyword-only
        Label -> ``(n, 2)`` waypoints (or ``og.PathGeometric``); each path gets
        its own colour and a legend entry.
    title : str or None, keyword-only
        Axes title; none when None.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    from matplotlib.figure import Figure

    filename = Path(filename)
    figure = Figure(figsize=DEFAULT_FIGSIZE)
    ax = figure.add_subplot()
    plot_map(world, ax)
    for k, (label, points) in enumerate((paths or {}).items()):
        plot_path(points, ax, label=str(label), color=PATH_COLORS[k % len(PATH_COLORS)])
    if paths:
        ax.legend(loc="best", fontsize=8, framealpha=0.9)
    if title is not None:
        ax.set_title(title)
    figure.tight_layout()
    filename.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(filename, dpi=DEFAULT_DPI)
    return filename


def main(argv: Sequence[str] | None = None) -> int:
    """Write ``<out>/<map>.png`` for bundled maps; the command behind ``docs/figures``."""
    names = bundled_map_names(robots=True)
    parser = argparse.ArgumentParser(prog="python -m ptr_ompl.plotting",
                                     description="Draw the bundled maps as PNG files.")
    parser.add_argument("--out", type=Path, default=Path("docs/figures"), help="output directory")
    parser.add_argument("--maps", nargs="+", choices=names, default=names, help="maps to draw")
    args = parser.parse_args(argv)
    for name in args.maps:
        world = load_map(name)
        written = save_map_figure(world, args.out / f"{name}.png",
                                  title=f"{name}: {len(world.obstacles)} obstacles")
        print(written)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
