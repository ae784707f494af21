"""ptr_ompl.plotting: artists returned, files written, bad input rejected, matplotlib kept optional."""

import struct
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.colors import to_rgba  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from ptr_ompl import ParameterError, PolygonMap, load_map  # noqa: E402
from ptr_ompl import plotting  # noqa: E402
from ptr_ompl.plotting import plot_map, plot_path, save_map_figure  # noqa: E402

SQUARE = [(40, 40), (60, 40), (60, 60), (40, 60)]
TRIANGLE = [(70, 10), (90, 10), (80, 30)]


@pytest.fixture
def world():
    return PolygonMap(100, 80, [SQUARE, TRIANGLE], (10, 10), (90, 70), name="small")


@pytest.fixture
def ax():
    return Figure().add_subplot()


def _png_size(path):
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", data[16:24])


class TestPlotMap:
    def test_one_patch_per_obstacle_with_its_vertices(self, world, ax):
        artists = plot_map(world, ax)
        assert len(artists.obstacles) == len(world.obstacles)
        for patch, polygon in zip(artists.obstacles, world.obstacles):
            assert np.allclose(patch.get_xy(), np.asarray(polygon.exterior.coords))
            assert patch.axes is ax

    def test_colours_follow_the_paper(self, world, ax):
        artists = plot_map(world, ax)
        assert artists.free.get_facecolor() == to_rgba("white")
        face, edge = artists.obstacles[0].get_facecolor(), artists.obstacles[0].get_edgecolor()
        assert sum(face[:3]) < 0.5, "obstacles are dark"
        assert edge != face
        green, purple = artists.start.get_facecolor(), artists.goal.get_facecolor()
        assert green[1] > green[0] and green[1] > green[2]
        assert purple[0] > purple[1] and purple[2] > purple[1]

    def test_start_and_goal_circles_and_labels(self, world, ax):
        artists = plot_map(world, ax)
        assert artists.start.center == pytest.approx(world.start)
        assert artists.goal.center == pytest.approx(world.goal)
        assert [t.get_text() for t in artists.labels] == ["S", "G"]
        assert artists.labels[1].get_position() == pytest.approx(world.goal)

    def test_bounds_and_equal_aspect(self, world, ax):
        plot_map(world, ax)
        assert ax.get_xlim() == (0.0, 100.0) and ax.get_ylim() == (0.0, 80.0)
        assert ax.get_aspect() == 1.0

    def test_free_rectangle_is_the_map(self, world, ax):
        free = plot_map(world, ax).free
        assert (free.get_x(), free.get_y(), free.get_width(), free.get_height()) == (0, 0, 100, 80)

    def test_without_axes_makes_a_figure(self, world):
        artists = plot_map(world)
        assert artists.free.axes is not None
        assert artists.free.axes is artists.start.axes

    def test_map_without_obstacles(self, ax):
        artists = plot_map(PolygonMap(50, 50, [], (1, 1), (49, 49)), ax)
        assert artists.obstacles == []

    def test_rejects_what_is_not_a_map(self, ax):
        with pytest.raises(ParameterError, match="PolygonMap"):
            plot_map({"width": 10}, ax)


class TestPlotPath:
    def test_polyline_through_the_points_with_markers(self, ax):
        points = [(0, 0), (10, 5), (20, 0)]
        line = plot_path(points, ax, label="RRT")
        assert np.array_equal(line.get_xydata(), np.asarray(points, dtype=float))
        assert line.get_label() == "RRT"
        assert line.get_marker() not in (None, "None", "", " ")
        assert line.axes is ax

    def test_style_overrides_defaults(self, ax):
        line = plot_path([(0, 0), (1, 1)], ax, color="black", marker="s", linewidth=4)
        assert line.get_color() == "black" and line.get_marker() == "s" and line.get_linewidth() == 4

    def test_single_point_is_drawn(self, ax):
        assert len(plot_path([[3, 4]], ax).get_xydata()) == 1

    def test_ompl_path_is_accepted(self, world, ax):
        from ptr_ompl.adapters import path_from_array

        ss = world.simple_setup()
        points = [(10, 10), (30, 70), (90, 70)]
        line = plot_path(path_from_array(ss.getSpaceInformation(), points), ax)
        assert np.allclose(line.get_xydata(), points)

    @pytest.mark.parametrize("bad", [[], [(1, 2, 3)], [1, 2, 3], [(0, 0), (np.nan, 1)], [(0, 0), (np.inf, 1)],
                                     "abc", [("a", "b")]])
    def test_bad_points_raise(self, bad, ax):
        with pytest.raises(ParameterError):
            plot_path(bad, ax)


class TestSaveMapFigure:
    def test_writes_a_png_of_the_documented_size(self, world, tmp_path):
        written = save_map_figure(world, tmp_path / "nested" / "map.png", title="small map")
        assert written == tmp_path / "nested" / "map.png"
        width, height = _png_size(written)
        expected = [round(v * plotting.DEFAULT_DPI) for v in plotting.DEFAULT_FIGSIZE]
        assert [width, height] == expected

    def test_paths_get_a_legend(self, world, tmp_path, monkeypatch):
        seen = {}
        original = plot_path

        def spy(points, ax=None, *, label=None, **style):
            line = original(points, ax, label=label, **style)
            seen[label] = line
            return line

        monkeypatch.setattr(plotting, "plot_path", spy)
        paths = {"RRT": [(10, 10), (30, 70), (90, 70)], "PTR": np.array([(10, 10), (90, 70)])}
        save_map_figure(world, tmp_path / "paths.png", paths=paths)
        assert set(seen) == {"RRT", "PTR"}
        assert seen["RRT"].get_color() != seen["PTR"].get_color()
        legend = seen["RRT"].axes.get_legend()
        assert [t.get_text() for t in legend.get_texts()] == ["RRT", "PTR"]

    def test_format_follows_the_suffix(self, world, tmp_path):
        written = save_map_figure(world, tmp_path / "map.svg")
        assert "<svg" in written.read_text(encoding="utf-8")[:500]

    def test_bad_path_in_dict_raises(self, world, tmp_path):
        with pytest.raises(ParameterError):
            save_map_figure(world, tmp_path / "x.png", paths={"bad": [(1, 2, 3)]})


def test_command_writes_one_png_per_requested_map(tmp_path, capsys):
    assert plotting.main(["--out", str(tmp_path), "--maps", "map3"]) == 0
    assert [p.name for p in tmp_path.iterdir()] == ["map3.png"]
    assert str(tmp_path / "map3.png") in capsys.readouterr().out


def test_bundled_map_draws_every_obstacle(ax):
    world = load_map("map3")
    assert len(plot_map(world, ax).obstacles) == 50


def test_importing_ptr_ompl_and_plotting_does_not_import_matplotlib():
    code = ("import sys, ptr_ompl, ptr_ompl.plotting; "
            "print('matplotlib' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"
