"""ptr_ompl.maps.images: bare images and ROS map_server YAML as exact polygon maps."""

import numpy as np
import pytest
from PIL import Image

from ptr_ompl import MapError, PolygonMap, load_map
from ptr_ompl.maps.images import load_image_map
from ptr_ompl.maps.raster import maze_grid, pixel_to_world


def _save(path, grid):
    """Occupied = black, free = white."""
    Image.fromarray(np.where(np.asarray(grid, dtype=bool), 0, 255).astype(np.uint8)).save(path)
    return path


def _yaml(path, **fields):
    import yaml

    path.write_text(yaml.safe_dump(fields), encoding="utf-8")
    return path


GRID = np.array([[0, 0, 0, 0, 0, 0],
                 [0, 1, 1, 0, 0, 0],
                 [0, 1, 0, 0, 1, 0],
                 [0, 0, 0, 1, 0, 0]], dtype=bool)   # (2,4) and (3,3) touch at a corner


def test_bare_image_is_in_pixel_units_with_y_the_row(tmp_path):
    world = load_map(_save(tmp_path / "g.pgm", GRID), start=(0.5, 0.5), goal=(5.5, 3.5))
    assert world.bounds == (0.0, 0.0, 6.0, 4.0)
    assert not world.is_free((1.5, 1.5)) and not world.is_free((2.5, 1.5))   # pixel (1, 2) = [2,3] x [1,2]
    assert world.is_free((3.5, 1.5))
    assert world.pinches == ((4.0, 3.0),)
    assert not world.segment_free((3.5, 2.5), (4.5, 3.5))                    # through the pinch


@pytest.mark.parametrize("suffix", [".ppm", ".png"])
def test_colour_images_need_every_channel_above_127(tmp_path, suffix):
    rgb = np.full((2, 3, 3), 255, dtype=np.uint8)
    rgb[0, 1] = (255, 128, 127)      # one channel at 127: occupied
    rgb[1, 2] = (128, 128, 128)      # all above 127: free
    path = tmp_path / f"c{suffix}"
    Image.fromarray(rgb).save(path)
    world = load_image_map(path, start=(0.5, 0.5), goal=(2.5, 1.5))
    assert not world.is_free((1.5, 0.5))
    assert world.is_free((2.5, 1.5))


def test_ros_round_trip_with_an_offset_origin_and_resolution_005(tmp_path):
    rng = np.random.default_rng(5)
    grid = rng.random((30, 40)) < 0.3
    grid[0, 0] = grid[29, 39] = False
    values = np.where(grid, 0, 254).astype(np.uint8)
    values[5, 5] = 205                                # unknown (occ = 0.196..0.65): occupied by default
    Image.fromarray(values).save(tmp_path / "m.pgm")
    _yaml(tmp_path / "m.yaml", image="m.pgm", resolution=0.05, origin=[-1.5, 2.25, 0.0], negate=0,
          occupied_thresh=0.65, free_thresh=0.196)
    origin, res = (-1.5, 2.25), 0.05
    # start: centre of pixel (row 0, col 0), the top-left one: y is near the map's top
    s = pixel_to_world(0, 0, grid.shape, origin=origin, resolution=res, flip_y=True)
    g = pixel_to_world(29, 39, grid.shape, origin=origin, resolution=res, flip_y=True)
    start, goal = ((s[0] + s[2]) / 2, (s[1] + s[3]) / 2), ((g[0] + g[2]) / 2, (g[1] + g[3]) / 2)
    assert start[1] > 3.5 and goal[1] < 2.35
    world = load_map(tmp_path / "m.yaml", start=start, goal=goal)
    assert world.bounds == pytest.approx((-1.5, 2.25, -1.5 + 40 * 0.05, 2.25 + 30 * 0.05))
    expected = grid.copy()
    expected[5, 5] = True
    centres = []
    for r in range(30):
        for c in range(40):
            x0, y0, x1, y1 = pixel_to_world(r, c, grid.shape, origin=origin, resolution=res, flip_y=True)
            centres.append(((x0 + x1) / 2, (y0 + y1) / 2))
    assert (world.points_free(centres) == ~expected.ravel()).all()
    # by hand: pixel (r, c) of the image is [x0 + c res, x0 + (c+1) res] x [y0 + (H-1-r) res, y0 + (H-r) res]
    r, c = np.argwhere(grid)[0]
    assert not world.is_free((-1.5 + (c + 0.5) * 0.05, 2.25 + (30 - r - 0.5) * 0.05))
    assert load_image_map(tmp_path / "m.yaml", start=start, goal=goal, unknown_free=True).is_free(centres[5 * 40 + 5])
    # ROS maps are in metres; the unit survives the JSON format, a bare image is in pixels
    assert world.units == "m" and PolygonMap.from_dict(world.to_dict()).units == "m"
    Image.fromarray(values).save(tmp_path / "m.png")
    assert load_map(tmp_path / "m.png", start=(0.5, 0.5), goal=(39.5, 29.5)).units == "px"


def test_negate_swaps_the_meaning_of_dark(tmp_path):
    Image.fromarray(np.array([[0, 255]], dtype=np.uint8)).save(tmp_path / "n.pgm")
    _yaml(tmp_path / "n.yaml", image="n.pgm", resolution=1.0, origin=[0, 0, 0], negate=1)
    world = load_map(tmp_path / "n.yaml", start=(0.25, 0.5), goal=(0.75, 0.5))
    assert world.is_free((0.5, 0.5)) and not world.is_free((1.5, 0.5))


def test_missing_start_or_goal_says_what_to_pass(tmp_path):
    path = _save(tmp_path / "g.pgm", GRID)
    with pytest.raises(MapError, match=r"pass start=\(x, y\).*--start X Y"):
        load_map(path, goal=(5.5, 3.5))
    with pytest.raises(MapError, match="--goal X Y"):
        load_map(path, start=(0.5, 0.5))


# The bad inputs (corrupt, truncated, empty or unsupported images, bad YAML fields, images above the pixel
# limit, start or goal outside or occupied, ...) are rows of IMAGE_CASES in tests/test_hostile_inputs.py.


def test_the_yaml_reads_only_the_image_it_names(tmp_path, monkeypatch):
    import PIL.Image

    _save(tmp_path / "ok.pgm", GRID)
    _save(tmp_path / "other.pgm", GRID)
    _yaml(tmp_path / "m.yaml", image="ok.pgm", resolution=1.0)
    opened = []
    real = PIL.Image.open
    monkeypatch.setattr(PIL.Image, "open", lambda f, *a, **k: (opened.append(str(f)), real(f, *a, **k))[1])
    load_map(tmp_path / "m.yaml", start=(0.5, 3.5), goal=(5.5, 0.5))
    assert opened == [str(tmp_path / "ok.pgm")]


def test_rrt_on_an_image_map_and_every_post_processor_stays_exactly_valid(tmp_path):
    from ompl import geometric as og
    from ompl import util as ou

    from ptr_ompl import POST_PROCESSORS, path_to_array, shortest_path
    from ptr_ompl.algorithms import homotopic_shortest_path
    from worlds import rrt_path

    grid = maze_grid(6, corridor=4, wall=2)
    grid[9:11, 9:11] = [[True, False], [False, True]]                # a pinch inside a corridor region
    world = load_map(_save(tmp_path / "maze.png", grid), start=(3.0, 3.0), goal=(34.0, 34.0), step=4.0)
    assert world.pinches
    ou.setLogLevel(ou.LogLevel.LOG_WARN)
    ss = rrt_path(world, 1)
    raw = path_to_array(ss.getSolutionPath())
    assert world.path_free(raw)
    best = shortest_path(world)
    assert world.path_free(best)
    taut = homotopic_shortest_path(world, raw)
    assert world.path_free(taut)
    si = ss.getSpaceInformation()
    for name, cls in POST_PROCESSORS.items():
        path = og.PathGeometric(ss.getSolutionPath())
        cls(si).shorten(path)
        assert world.path_free(path_to_array(path)), name
    simplifier = og.PathSimplifier(si)
    for name, run in (("reduceVertices", simplifier.reduceVertices),
                      ("partialShortcutPath", simplifier.partialShortcutPath),
                      ("ropeShortcutPath", lambda p: simplifier.ropeShortcutPath(p, 1.0)),
                      ("simplifyMax", simplifier.simplifyMax)):
        path = og.PathGeometric(ss.getSolutionPath())
        run(path)
        assert world.path_free(path_to_array(path)), name


def test_bundled_image_maps_are_reproduced_by_their_generator(tmp_path):
    from ptr_ompl.maps.images import make_bundled_image_maps
    from ptr_ompl.maps.loading import bundled_dir

    make_bundled_image_maps(tmp_path)
    maps = bundled_dir() / "images"
    for name in ("maze.pgm", "maze.yaml", "floorplan.pgm", "floorplan.yaml"):
        assert (tmp_path / name).read_bytes() == (maps / name).read_bytes(), name
    maze = load_map("maze")
    plan = load_map("floorplan")
    assert maze.bounds == pytest.approx((0, 0, 9.8, 9.8)) and len(plan.pinches) == 2
    assert plan.bounds == pytest.approx((-9, -6, 9, 6))
    # the image-source JSON files give their start and goal to the YAML they name
    assert load_map(maps / "maze.yaml", start=maze.start, goal=maze.goal).free_region.equals(maze.free_region)


def test_the_raster_checker_looks_up_one_pixel_per_state_and_counts_it():
    from ompl import base as ob

    from ptr_ompl.adapters.raster_checker import RasterValidityChecker

    world = load_map("floorplan")
    from ptr_ompl.maps.images import read_image, read_ros_yaml, ros_occupancy
    from ptr_ompl.maps.loading import bundled_dir

    image, resolution, origin, negate, occ, free, _ = read_ros_yaml(bundled_dir() / "images" / "floorplan.yaml")
    grid = ros_occupancy(read_image(image), negate=negate, occupied_thresh=occ, free_thresh=free)
    si = ob.SpaceInformation(world.simple_setup().getStateSpace())
    checker = RasterValidityChecker(si, grid, origin=origin, resolution=resolution, flip_y=True)
    state = si.allocState()
    rng = np.random.default_rng(0)
    h, w = grid.shape
    for r, c in rng.integers(0, (h, w), size=(200, 2)):
        x0, y0, x1, y1 = pixel_to_world(r, c, grid.shape, origin=origin, resolution=resolution, flip_y=True)
        state[0], state[1] = (x0 + x1) / 2, (y0 + y1) / 2            # a pixel's centre: its own cell
        assert checker.isValid(state) == (not grid[r, c])
        # the exact map agrees at pixel centres (pinch points lie on corners, never at a centre)
        assert world.is_free(((x0 + x1) / 2, (y0 + y1) / 2)) == (not grid[r, c])
    state[0], state[1] = origin[0] - 0.01, origin[1]
    assert not checker.isValid(state)                                 # off the map
    assert checker.calls == 201
