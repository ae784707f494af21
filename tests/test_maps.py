"""The bundled maps (maps/map1.json .. map4.json, workcell.json, doors.json): shape, query, connectivity, canonical files."""

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
import shapely

from ptr_ompl import PolygonMap, bundled_map_names, load_map
from ptr_ompl.maps.loading import bundled_dir

PAPER_MAPS = ["map1", "map2", "map3", "map4"]
ROBOT_MAPS = ["doors", "workcell"]     # drawn for the box of --robot box 6 2 and the planar arm of --robot arm N
SIZES = {"doors": (100.0, 100.0, 30.0)}   # width, height, step; the others are the paper's 600 x 600 px, step 30


def test_the_four_paper_maps_are_bundled():
    assert set(PAPER_MAPS) <= set(bundled_map_names())


def test_robot_maps_are_listed_only_when_asked_so_the_defaults_stay_the_papers_four():
    assert bundled_map_names() == PAPER_MAPS
    assert bundled_map_names(robots=True) == sorted(PAPER_MAPS + ROBOT_MAPS)
    assert set(ROBOT_MAPS) <= set(bundled_map_names(images=True, robots=True))


@pytest.fixture(params=PAPER_MAPS + ROBOT_MAPS)
def world(request):
    return load_map(request.param)


def test_size_step_and_name(world):
    assert (world.width, world.height, world.step) == SIZES.get(world.name, (600.0, 600.0, 30.0))
    assert world.name in PAPER_MAPS + ROBOT_MAPS
    assert world.description.strip(), "each bundled map says how it was designed"


def test_start_and_goal_are_free_and_apart(world):
    assert world.is_free(world.start) and world.is_free(world.goal)
    # strictly inside the free space, not just on an obstacle's boundary
    assert world.signed_distance(world.start) > 0 and world.signed_distance(world.goal) > 0
    assert math.dist(world.start, world.goal) > world.step


def test_start_and_goal_are_in_one_free_component(world):
    parts = shapely.get_parts(world.free_region)
    start, goal = shapely.Point(world.start), shapely.Point(world.goal)
    holding_start = [p for p in parts if p.covers(start)]
    assert holding_start, "the start lies in no part of the free region"
    assert any(p.covers(goal) for p in holding_start)


def test_start_and_goal_cannot_see_each_other(world):
    # every map makes the planner go around something
    assert not world.segment_free(world.start, world.goal)


def test_file_round_trip_is_unchanged(world, tmp_path):
    copy_file = tmp_path / f"{world.name}.json"
    world.to_file(copy_file)
    again = PolygonMap.from_file(copy_file)
    assert again.to_dict() == world.to_dict()
    # the bundled file is exactly what to_file writes: the canonical layout
    bundled = (bundled_dir() / f"{world.name}.json").read_text(encoding="utf-8")
    assert copy_file.read_text(encoding="utf-8") == bundled


def _is_square(polygon):
    corners = np.asarray(polygon.exterior.coords)[:-1]
    if len(corners) != 4:
        return False
    sides = np.hypot(*np.diff(np.vstack([corners, corners[:1]]), axis=0).T)
    diagonals = [math.dist(corners[0], corners[2]), math.dist(corners[1], corners[3])]
    return (np.allclose(sides, sides[0], rtol=1e-9)
            and math.isclose(diagonals[0], diagonals[1], rel_tol=1e-9)
            and math.isclose(polygon.area, sides[0] ** 2, rel_tol=1e-9))


def test_map3_has_exactly_50_squares():
    world = load_map("map3")
    assert len(world.obstacles) == 50
    assert all(_is_square(p) for p in world.obstacles)


def test_square_check_rejects_other_quadrilaterals():
    rectangle = shapely.Polygon([(0, 0), (2, 0), (2, 1), (0, 1)])
    rhombus = shapely.Polygon([(0, 0), (2, 0), (3, 1.5), (1, 1.5)])
    assert _is_square(shapely.box(0, 0, 3, 3))
    assert not _is_square(rectangle) and not _is_square(rhombus)


def test_map4_passages_are_narrower_than_the_step():
    # its point is narrow passages: every wall gap is below one RRT step wide
    world = load_map("map4")
    gaps = [a.distance(b) for i, a in enumerate(world.obstacles) for b in world.obstacles[i + 1:]
            if 0 < a.distance(b) < 100]
    assert gaps and max(gaps) < world.step


def test_the_example_file_in_docs_maps_md_is_a_valid_map(tmp_path):
    doc = (Path(__file__).resolve().parent.parent / "docs" / "maps.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```json\n(.*?)```", doc, flags=re.S)
    assert len(blocks) == 1
    example = tmp_path / "example.json"
    example.write_text(blocks[0], encoding="utf-8")
    world = PolygonMap.from_file(example)
    assert world.name == "corridor" and len(world.obstacles) == 3
    assert set(json.loads(blocks[0])) == set(world.to_dict())   # the example uses every field
    assert not world.segment_free(world.start, world.goal)


@pytest.mark.parametrize("links", [7, 10])
def test_workcell_gives_the_arm_a_query_whose_straight_joint_motion_collides(links):
    # the map's point for the arm: a valid start and goal, and no straight joint-space motion between them
    from ompl import base as ob

    from ptr_ompl.adapters.spaces import state_writer
    from ptr_ompl.robots.planar_arm import PlanarArm

    arm = PlanarArm(load_map("workcell"), links)
    start, goal = arm.start_goal()
    assert arm.valid_rows([start, goal]).all()
    assert np.allclose(arm.tip_xy([goal])[0], load_map("workcell").goal, atol=1e-6)
    space = arm.make_space()
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(arm.make_state_test())
    si.setStateValidityCheckingResolution(0.01)           # OMPL's default, as the bench uses it
    si.setup()
    a, b, write = si.allocState(), si.allocState(), state_writer(space)
    write(a, start)
    write(b, goal)
    assert si.isValid(a) and si.isValid(b)
    assert not si.checkMotion(a, b)


def test_doors_lets_the_6_x_2_box_through_each_door_only_near_its_middle():
    # the map's point for --robot box 6 2: every door is 7 px wide, the box's greatest extent across a
    # door (its diagonal, 6.32 px) fits, but the margin is small: turned across the door, the box's centre
    # has 1 px of play in a 7 px door (6 px of box), so a point's path is far from a box's
    from ptr_ompl.robots.footprint import box_footprint_test

    world = load_map("doors")
    fits = box_footprint_test(world, 6.0, 2.0)
    assert fits(*world.start, 0.0) and fits(*world.goal, 0.0)
    for x, door in ((36.25, 25.0), (66.25, 75.0)):              # each wall's middle, each door's middle
        assert fits(x, door, 0.0) and fits(x, door, math.pi / 2) and fits(x, door, math.atan2(6.0, 2.0))
        assert fits(x, door + 0.45, math.pi / 2) and not fits(x, door + 0.55, math.pi / 2)
        assert fits(x, door + 2.45, 0.0) and not fits(x, door + 2.55, 0.0)
        assert not fits(x, door + 10.0, 0.0)                    # in the wall
    # and the straight SE(2) motion from start to goal collides (OMPL's own check, default resolution)
    from ompl import base as ob

    from ptr_ompl.adapters.spaces import state_writer
    from ptr_ompl.robots import make_robot

    box = make_robot(world, ["box", "6", "2"])
    space = box.make_space()
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(box.make_state_test())
    si.setup()
    a, b, write = si.allocState(), si.allocState(), state_writer(space)
    start, goal = box.start_goal()
    write(a, start)
    write(b, goal)
    assert si.isValid(a) and si.isValid(b) and not si.checkMotion(a, b)
