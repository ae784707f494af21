"""How fast an occupancy grid becomes an exact map, and what an exact motion check costs on it.

Run ``python -m studies.raster_speed [--size N] [--repeats K]``: it
generates a maze-like grid (3-px corridors, 2-px walls, about 40% occupied,
seed 0), times :func:`~ptr_ompl.maps.raster.occupancy_to_polygons`, the whole
PolygonMap construction from the grid and :func:`~ptr_ompl.maps.load_map` of it
saved as a PGM (best of K runs), and the exact motion check
``world.motion_free`` per call on 20,000 random segments (each 5% of the map
long) on that map and on the bundled map1.
"""

from __future__ import annotations

import argparse
import math
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import shapely
from PIL import Image

from ptr_ompl.maps import load_map
from ptr_ompl.maps.images import load_image_map, polygon_map_from_grid
from ptr_ompl.maps.raster import maze_grid, occupancy_to_polygons

__all__ = ["speed_report", "main"]


def speed_report(size=1000, *, repeats=3, out=sys.stdout):
    """Print the time to polygonize (and build a PolygonMap of) a ``size``-px maze, and motion-check costs.

    The maze has 3-px corridors and 2-px walls (40% occupied). Figures: the
    best of ``repeats`` runs of :func:`occupancy_to_polygons`, of the whole
    PolygonMap construction from the grid, and the exact motion check
    ``world.motion_free`` per call on random segments (each ~5% of the map
    long) on this map and on the bundled map1.
    """

    cells = (size - 2) // 5
    grid = maze_grid(cells)
    print(f"maze {grid.shape[1]} x {grid.shape[0]} px, {100 * grid.mean():.1f}% occupied", file=out)
    best = math.inf
    for _ in range(repeats):
        t = time.perf_counter()
        poly = occupancy_to_polygons(grid)
        best = min(best, time.perf_counter() - t)
    print(f"occupancy_to_polygons: {best:.3f} s ({shapely.get_num_coordinates(poly.region)} vertices, "
          f"{len(poly.pinches)} pinches)", file=out)
    free = np.argwhere(~grid)
    start = tuple(free[0][::-1] + 0.5)
    goal = tuple(free[-1][::-1] + 0.5)
    best = math.inf
    for _ in range(repeats):
        t = time.perf_counter()
        world = polygon_map_from_grid(grid, start=start, goal=goal, name="maze")
        best = min(best, time.perf_counter() - t)
    print(f"PolygonMap from the grid (polygonize + free region + prepare): {best:.3f} s", file=out)
    with tempfile.TemporaryDirectory() as tmp:
        pgm = Path(tmp) / "maze.pgm"
        Image.fromarray(np.where(grid, 0, 255).astype(np.uint8)).save(pgm)
        best = math.inf
        for _ in range(repeats):
            t = time.perf_counter()
            load_image_map(pgm, start=start, goal=goal)
            best = min(best, time.perf_counter() - t)
    print(f"load_image_map of it as a PGM (read + threshold + polygonize + PolygonMap): {best:.3f} s", file=out)
    for label, w in (("maze", world), ("map1", load_map("map1"))):
        rng = np.random.default_rng(0)
        x0, y0, x1, y1 = w.bounds
        n = 20000
        a = rng.uniform((x0, y0), (x1, y1), size=(n, 2))
        length = 0.05 * max(x1 - x0, y1 - y0)
        ang = rng.uniform(0, 2 * math.pi, n)
        b = np.clip(a + length * np.column_stack([np.cos(ang), np.sin(ang)]), (x0, y0), (x1, y1))
        args = [(float(p[0]), float(p[1]), float(q[0]), float(q[1])) for p, q in zip(a, b)]
        mf = w.motion_free
        t = time.perf_counter()
        hits = sum(mf(*s) for s in args)
        dt = time.perf_counter() - t
        print(f"motion_free on {label}: {1e6 * dt / n:.2f} us per call ({n} segments of length "
              f"{length:g}, {100 * hits / n:.0f}% free)", file=out)



def main(argv=None):
    """Entry point of ``python -m studies.raster_speed``."""
    parser = argparse.ArgumentParser(prog="python -m studies.raster_speed", description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=1000, help="grid side in pixels (default 1000)")
    parser.add_argument("--repeats", type=int, default=3, help="runs per timing, the best is printed (default 3)")
    args = parser.parse_args(argv)
    speed_report(args.size, repeats=args.repeats)
    return 0


if __name__ == "__main__":
    sys.exit(main())
