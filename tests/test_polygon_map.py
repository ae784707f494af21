"""PolygonMap: geometry semantics, validation and the file format."""

import json
import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from ptr_ompl import MapError, ParameterError, PolygonMap, PtrOmplError, bundled_map_names, load_map
from worlds import obstacles, probe_world

SQUARE = [(40, 40), (60, 40), (60, 60), (40, 60)]


def world(obs=(SQUARE,), start=(10, 10), goal=(90, 90), **kw):
    return PolygonMap(100, 100, list(obs), start, goal, **kw)


class TestSemantics:
    def test_interior_is_blocked_boundary_is_free(self):
        w = world()
        assert not w.is_free((50, 50))
        assert w.is_free((40, 50)) and w.is_free((40, 40))

    def test_outside_the_map_is_a_collision(self):
        w = world()
        assert not w.is_free((-0.1, 50)) and not w.is_free((50, 100.1))
        assert w.is_free((0, 0)) and w.is_free((100, 100))
        assert not w.segment_free((10, 10), (110, 10))

    def test_segments_may_touch_corners_and_slide_along_edges(self):
        w = world()
        assert w.segment_free((30, 30), (40, 40))          # ends on a corner
        assert w.segment_free((30, 50), (50, 30))          # passes below-left of corner (40, 40)
        assert w.segment_free((30, 30), (70, 30))
        assert w.segment_free((40, 30), (40, 70))          # slides along the left edge
        assert w.segment_free((30, 70), (70, 30)) is False  # cuts through the square
        assert w.segment_free((20, 60), (60, 20)) is True   # passes exactly through corner (40, 40)

    def test_crossing_the_interior_is_blocked_even_between_free_ends(self):
        assert not world().segment_free((30, 50), (70, 50))

    def test_no_zero_width_gaps(self):
        # two abutting squares: their shared edge is inside the obstacle region
        w = world(obs=[SQUARE, [(60, 40), (80, 40), (80, 60), (60, 60)]])
        assert not w.is_free((60, 50)) and not w.segment_free((60, 30), (60, 70))
        # an obstacle flush with the map border leaves no gap behind it
        w = world(obs=[[(0, 20), (10, 20), (10, 80), (0, 80)]])
        assert not w.segment_free((0, 10), (0, 90)) and w.segment_free((10, 10), (10, 90))
        # squares meeting at one corner leave that point free
        w = world(obs=[SQUARE, [(60, 60), (80, 60), (80, 80), (60, 80)]])
        assert w.is_free((60, 60)) and w.segment_free((50, 70), (70, 50))

    def test_start_on_a_shared_edge_is_refused(self):
        with pytest.raises(MapError, match="obstacle region"):
            world(obs=[SQUARE, [(60, 40), (80, 40), (80, 60), (60, 60)]], start=(60, 50))

    def test_overlapping_obstacles(self):
        w = world(obs=[SQUARE, [(50, 50), (70, 50), (70, 70), (50, 70)]])
        assert not w.is_free((55, 55)) and not w.is_free((65, 65))
        assert not w.segment_free((45, 30), (45, 80))
        assert w.segment_free((70, 30), (70, 80))

    def test_zero_length_segment_is_its_point(self):
        w = world()
        assert w.segment_free((10, 10), (10, 10))
        assert not w.segment_free((50, 50), (50, 50))
        assert w.segment_free((40, 50), (40, 50))

    def test_clearance(self):
        w = world()
        assert w.is_free((35, 50), clearance=5.0) and not w.is_free((35.1, 50), clearance=5.0)
        assert w.segment_free((35, 0), (35, 100), clearance=5.0)
        assert not w.segment_free((36, 0), (36, 100), clearance=5.0)

    def test_non_finite_coordinates_are_never_free(self):
        w = world()
        assert not w.is_free((math.nan, 10))
        assert not w.segment_free((10, 10), (math.inf, 10))
        assert list(w.segments_free([[10, 10], [math.nan, 1]], [[20, 20], [2, 2]])) == [True, False]

    def test_signed_distance(self):
        w = world()
        assert w.signed_distance((30, 50)) == pytest.approx(10.0)
        assert w.signed_distance((50, 50)) == pytest.approx(-10.0)
        assert w.signed_distance((40, 50)) == 0.0
        assert world(obs=[]).signed_distance((5, 5)) == math.inf

    def test_negative_or_nan_clearance_is_refused(self):
        for bad in (-1.0, math.nan, "1"):
            with pytest.raises(ParameterError, match="clearance"):
                world().is_free((10, 10), clearance=bad)

    def test_path_free(self):
        w = world()
        assert w.path_free([(10, 10), (30, 70), (90, 90)])
        assert not w.path_free([(10, 10), (90, 90)])
        assert not w.path_free([])


def reference_segment_free(w, a, b):
    """The documented rule, written independently: the segment misses the interior of the obstacle
    region (the union of the obstacles and a frame around the map)."""
    frame = shapely.box(-10, -10, 110, 110).difference(shapely.box(0, 0, 100, 100))
    region = shapely.union_all([frame, *w.obstacles])
    line = shapely.LineString([a, b]) if a != b else shapely.Point(a)
    return not (shapely.intersects(region, line) and not shapely.touches(region, line))


def probe_points(obs):
    """Points to probe a world with: anywhere in and around the map, or on an obstacle's corner."""
    coord = st.floats(-5, 105, allow_nan=False).map(lambda v: round(v, 1))
    corners = [v for o in obs for v in o]
    pick = st.sampled_from(corners) if corners else st.tuples(coord, coord)
    return st.one_of(st.tuples(coord, coord), pick)


@settings(max_examples=80, deadline=None)
@given(obs=obstacles(), data=st.data())
def test_vectorized_segment_test_matches_the_rule(obs, data):
    w = probe_world(obs)
    point = probe_points(obs)
    segs = data.draw(st.lists(st.tuples(point, point), min_size=1, max_size=20))
    a = np.array([s[0] for s in segs], dtype=float)
    b = np.array([s[1] for s in segs], dtype=float)
    got = w.segments_free(a, b)
    want = [reference_segment_free(w, tuple(map(float, s[0])), tuple(map(float, s[1]))) for s in segs]
    assert list(got) == want
    assert [w.segment_free(p, q) for p, q in segs] == want
    pairs = np.array([[2 * i, 2 * i + 1] for i in range(len(segs))])
    assert list(w.pairs_free(np.stack([a, b], axis=1).reshape(-1, 2), pairs)) == want


@settings(max_examples=80, deadline=None)
@given(obs=obstacles(), data=st.data())
def test_whole_polyline_test_agrees_with_its_segments(obs, data):
    # the post-processors validate an input path with one predicate on the whole polyline
    w = probe_world(obs)
    xy = np.array(data.draw(st.lists(probe_points(obs), min_size=2, max_size=12)), dtype=float)
    eps = data.draw(st.sampled_from([0.0, 1.5]))
    segments = w.finite_segments_free(np.stack([xy[:-1], xy[1:]], axis=1), eps)
    assert w.finite_polyline_free(xy, eps) is bool(segments.all())


def test_whole_polyline_test_sees_a_pinch_point():
    world = PolygonMap(20, 20, [[(-10, -10), (0, -10), (0, 0), (-10, 0)], [(0, 0), (10, 0), (10, 10), (0, 10)]],
                       (-5, 5), (5, -5), origin=(-10, -10), pinches=[(0, 0)])
    assert not world.finite_polyline_free(np.array([(-5, 5), (-2, 2), (5, -5)], dtype=float))
    assert world.finite_polyline_free(np.array([(-5, 5), (-2, 2), (-1, 1)], dtype=float))


class TestValidation:
    @pytest.mark.parametrize("obs, rule", [
        ([[(0, 0), (10, 10), (10, 0), (0, 10)]], "not a simple polygon"),
        ([[(0, 0), (10, 0), (20, 0)]], "zero area"),
        ([[(0, 0), (10, 0)]], "at least 3"),
        ([[(90, 90), (110, 90), (110, 110)]], "outside the map"),
        ([[(0, 0), (10, 0), (math.nan, 5)]], "must be finite"),
        ([[(0, 0), (10, 0), ("a", 5)]], "must be a number"),
        ([[(0, 0), (10, 0), (5,)]], "pair of numbers"),
        (["abc"], "list of"),
        ([shapely.Point(1, 1)], "Point"),
        ([{"shell": [(10, 10), (50, 10), (50, 50)], "holes": [[(60, 60), (70, 60), (70, 70)]]}], "holes must lie inside"),
        ([{"shell": [(10, 10), (50, 10), (50, 50)], "colour": "red"}], "must have a 'shell'"),
        ([{"holes": []}], "must have a 'shell'"),
    ])
    def test_bad_obstacles(self, obs, rule):
        with pytest.raises(MapError, match=rule) as info:
            world(obs=obs, start=(95, 5), goal=(95, 15))
        assert "obstacle 0" in str(info.value) or "obstacles" in str(info.value)

    def test_start_inside_obstacle_names_the_obstacle(self):
        with pytest.raises(MapError, match=r"start \(50.0, 50.0\) lies inside obstacle 0"):
            world(start=(50, 50))

    @pytest.mark.parametrize("goal, rule", [((101, 5), "outside the map"), ((10, 10), "must differ"),
                                            ((math.inf, 1), "finite"), ((1, 2, 3), "pair")])
    def test_bad_goal(self, goal, rule):
        with pytest.raises(MapError, match=rule):
            world(goal=goal)

    @pytest.mark.parametrize("kw, rule", [({"step": 0}, "step"), ({"step": True}, "number"),
                                          ({"name": 3}, "name")])
    def test_bad_options(self, kw, rule):
        with pytest.raises(MapError, match=rule):
            world(**kw)

    def test_errors_are_value_errors_of_the_hierarchy(self):
        with pytest.raises(ValueError):
            world(start=(50, 50))
        assert issubclass(MapError, PtrOmplError)

    def test_clockwise_polygons_are_accepted_and_kept_as_given(self, tmp_path):
        cw = [(40, 40), (40, 60), (60, 60), (60, 40)]
        w = world(obs=[cw])
        assert not w.is_free((50, 50))
        w.to_file(tmp_path / "cw.json")
        assert json.loads((tmp_path / "cw.json").read_text())["obstacles"][0] == [list(map(float, v)) for v in cw]

    def test_closing_vertex_is_optional(self):
        assert world(obs=[SQUARE + [SQUARE[0]]]).obstacles[0].equals(world().obstacles[0])


class TestFiles:
    def test_round_trip(self, tmp_path):
        w = world(name="square", description="one square", step=7.5)
        w.to_file(tmp_path / "m.json")
        back = PolygonMap.from_file(tmp_path / "m.json")
        assert back.to_dict() == w.to_dict()
        assert back.step == 7.5 and back.description == "one square"

    def test_name_defaults_to_the_file_stem(self, tmp_path):
        data = world().to_dict()
        data.pop("name", None)
        (tmp_path / "mine.json").write_text(json.dumps(data))
        assert PolygonMap.from_file(tmp_path / "mine.json").name == "mine"

    @pytest.mark.parametrize("text, rule", [
        ("{", "not valid JSON"),
        ("[]", "top level must be a JSON object"),
        ('{"version": 1}', "missing field"),
        (None, "unknown field"),
        (None, "version 2 is not supported"),
        (None, "NaN is not allowed"),
        (None, "format 'other' is not"),
    ])
    def test_bad_files_name_the_file_and_rule(self, tmp_path, text, rule):
        data = world().to_dict()
        if rule == "unknown field":
            data["obstacle"] = []
        elif rule.startswith("version"):
            data["version"] = 2
        elif rule.startswith("format"):
            data["format"] = "other"
        if text is None:
            text = json.dumps(data)
            if rule.startswith("NaN"):
                text = text.replace('"width": 100.0', '"width": NaN')
        path = tmp_path / "bad.json"
        path.write_text(text)
        with pytest.raises(MapError, match=rule) as info:
            PolygonMap.from_file(path)
        assert "bad.json" in str(info.value)

    def test_missing_file(self, tmp_path):
        with pytest.raises(MapError, match="no such map file"):
            PolygonMap.from_file(tmp_path / "nope.json")

    def test_load_map_refuses_unknown_names(self):
        with pytest.raises(MapError, match="neither a bundled map"):
            load_map("map99")

    def test_load_map_takes_a_path(self, tmp_path):
        world(name="x").to_file(tmp_path / "x.json")
        assert load_map(tmp_path / "x.json").name == "x"
        assert load_map(str(tmp_path / "x.json")).name == "x"


def test_bundled_maps_are_the_papers_four():
    assert bundled_map_names() == ["map1", "map2", "map3", "map4"]
    for name in bundled_map_names():
        w = load_map(name)
        assert w.name == name and (w.width, w.height, w.step) == (600, 600, 30)


def test_an_obstacle_with_a_hole_keeps_the_hole_free_and_round_trips(tmp_path):
    ring = shapely.box(10, 10, 50, 50).difference(shapely.box(20, 20, 40, 40))
    world = PolygonMap(100, 100, [ring], (5, 5), (30, 30), name="ring")   # the goal lies in the hole
    assert world.is_free((30, 30)) and not world.is_free((15, 30))
    assert not world.segment_free((5, 5), (30, 30))                  # the ring is in the way
    assert world.segment_free((21, 21), (39, 39))                    # inside the hole
    world.to_file(tmp_path / "ring.json")
    again = PolygonMap.from_file(tmp_path / "ring.json")
    assert again.to_dict() == world.to_dict()
    assert again.free_region.equals(world.free_region)
    assert isinstance(world.to_dict()["obstacles"][0], dict)          # {"shell": ..., "holes": ...}


def test_origin_and_pinches_move_the_map_and_block_the_corner(tmp_path):
    # two squares touching at (0, 0), the map's centre: the corner is a pinch point
    world = PolygonMap(20, 20, [[(-10, -10), (0, -10), (0, 0), (-10, 0)], [(0, 0), (10, 0), (10, 10), (0, 10)]],
                       (-5, 5), (5, -5), origin=(-10, -10), pinches=[(0, 0)], name="pinch")
    assert world.bounds == (-10.0, -10.0, 10.0, 10.0)
    assert not world.segment_free((-5, 5), (5, -5))                  # through the pinch
    assert world.segment_free((-5, 5), (-1, 1)) and not world.is_free((0, 0))
    assert not world.is_free((-10.5, 0))                              # outside the moved map
    world.to_file(tmp_path / "pinch.json")
    again = PolygonMap.from_file(tmp_path / "pinch.json")
    assert again.pinches == world.pinches and again.origin == world.origin
    assert not again.segment_free((-5, 5), (5, -5))


@pytest.mark.parametrize("units", ["", "m/s", "metre s", 5, None, "x" * 17, "µm"])
def test_a_unit_name_must_be_1_to_16_ascii_letters(units):
    with pytest.raises(MapError, match="units .* must be a unit name of 1 to 16 ASCII letters"):
        PolygonMap(10, 10, [], (1, 1), (9, 9), units=units)


def test_units_default_to_px_and_round_trip_through_the_file(tmp_path):
    world = PolygonMap(10, 10, [], (1, 1), (9, 9))
    assert world.units == "px" and "units" not in world.to_dict()
    PolygonMap(10, 10, [], (1, 1), (9, 9), units="ft").to_file(tmp_path / "ft.json")
    assert json.loads((tmp_path / "ft.json").read_text())["units"] == "ft"
    assert PolygonMap.from_file(tmp_path / "ft.json").units == "ft"
