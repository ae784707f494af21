"""Robot scenes (ptr_ompl.robots) and the bench on them: --robot KIND [ARGS ...], the new record fields."""

import math

import numpy as np
import pytest
from ompl import base as ob

from ptr_ompl import ParameterError, StateSpaceError, load_map
from ptr_ompl.adapters.spaces import state_writer
from ptr_ompl.benchmark import run_benchmark
from ptr_ompl.benchmark.figures import write_figures
from ptr_ompl.benchmark.markdown import format_markdown
from ptr_ompl.benchmark.methods import OMPL_METHODS
from ptr_ompl.benchmark.ompl_log import format_ompl_log
from ptr_ompl.benchmark.records import PathRecord
from ptr_ompl.benchmark.report import write_csv
from ptr_ompl.cli import main
from ptr_ompl.robots import ROBOT_KINDS, RobotScene, make_robot, registry


@pytest.fixture(scope="module")
def map1():
    return load_map("map1")


def test_car_scenes_use_ompls_car_spaces_with_the_maps_bounds(map1):
    dubins, reeds = make_robot(map1, ["car", "dubins", "20"]), make_robot(map1, "car reeds 20")
    assert dubins.kind == "car dubins 20" and reeds.kind == "car reeds 20"
    space = dubins.make_space()
    assert isinstance(space, ob.DubinsStateSpace) and not space.hasSymmetricDistance()
    assert isinstance(reeds.make_space(), ob.ReedsSheppStateSpace)
    assert space is not dubins.make_space()                      # a new space per call
    bounds = space.getBounds()
    assert (bounds.low[0], bounds.low[1], bounds.high[0], bounds.high[1]) == tuple(map1.bounds)
    assert "turning radius 20 px" in dubins.space_name and dubins.units == "px"
    assert dubins.planner_range == map1.step and dubins.map_lengths
    # the footprint is one map step long and half a step wide, tested exactly: at the start it fits ...
    test = dubins.make_state_test()
    start, goal = dubins.start_goal()
    assert start == (*map1.start, 0.0) and goal == (*map1.goal, 0.0)
    state = ob.SpaceInformation(space).allocState()
    write = state_writer(space)
    write(state, start)
    assert test(state)
    # ... and a box of that size placed with a corner over an obstacle's edge does not
    x0, y0, _, y1 = map1.obstacles[0].bounds
    write(state, (x0 - 0.4 * map1.step, (y0 + y1) / 2, 0.0))    # the car's front half inside the obstacle
    assert not test(state)


def test_box_is_the_short_form_of_two_numbers(map1):
    assert make_robot(map1, ["20", "10"]).kind == make_robot(map1, "box 20 10").kind == "box 20 10"
    assert isinstance(make_robot(map1, (6, 2)).make_space(), ob.SE2StateSpace)
    assert RobotScene.tip_xy(None, np.array([[1.0, 2.0, 0.5]])).tolist() == [[1.0, 2.0]]


@pytest.mark.parametrize("args, fragment", [
    (["plane", "3"], "unknown robot kind 'plane'; choose from box W H, car dubins|reeds RADIUS"),
    (["car", "tank", "20"], "a model (dubins or reeds)"),
    (["car", "dubins", "-3"], "RADIUS '-3' must be a finite length > 0"),
    (["car", "dubins"], "got ['dubins']"),
    (["box", "6"], "two lengths W H"),
    (["box", "6", "nan"], "H 'nan' must be a finite length > 0"),
    (["box", "200", "200"], "footprint at the start"),
])
def test_bad_kinds_and_arguments_raise_one_clear_error(map1, args, fragment):
    with pytest.raises(ParameterError) as caught:
        make_robot(map1, args)
    assert fragment in str(caught.value) and "\n" not in str(caught.value)


@pytest.mark.parametrize("argv, fragment", [
    (["--robot", "plane"], "unknown robot kind 'plane'"),
    (["--robot", "car", "dubins", "x"], "RADIUS 'x'"),
    (["--robot", "car", "dubins", "20", "--checker", "exact"], "--checker exact"),
])
def test_cli_bad_robot_is_one_line_and_exit_status_2(argv, fragment, capsys):
    assert main(["bench", "--maps", "map3", "--trials", "1", *argv]) == 2
    err = capsys.readouterr().err
    assert fragment in err and len(err.strip().splitlines()) == 1


def test_perturb_path_is_one_of_ompls_methods():
    assert "perturbPath" in OMPL_METHODS


@pytest.mark.parametrize("model", ["dubins", "reeds"])
def test_car_runs_end_to_end_on_map1(model):
    methods = ("PTR", "TautDropIn", "perturbPath", "simplifyMax")
    result = run_benchmark(["map1"], trials=1, seed=1, methods=methods, robot=f"car {model} 20", resolution=0.05,
                           keep_paths=True)
    config = result["config"]
    assert config["robot"] == f"car {model} 20" and config["checker"] == "discrete"
    assert config["state_space"].startswith({"dubins": "DubinsStateSpace", "reeds": "ReedsSheppStateSpace"}[model])
    run = result["maps"]["map1"]["runs"][0]
    assert run.solved
    assert run.raw.cache_hits is None and run.raw.input_checks is None
    assert 0 < run.raw.checker_ms < run.raw.time_ms
    for name in methods:
        record = run.methods[name]
        assert isinstance(record, PathRecord), record
        assert record.valid_own and record.length <= run.raw.length + 1e-9
        assert 0 <= record.checker_ms <= record.time_ms
        assert run.paths[name][0] == pytest.approx(list(load_map("map1").start))
    assert isinstance(run.methods["TautDropIn"].cache_hits, int)
    assert run.methods["PTR"].cache_hits is None and run.methods["perturbPath"].cache_hits is None
    summary = result["maps"]["map1"]["methods"]["PTR"]
    record = run.methods["PTR"]
    assert summary["own_us_per_call_median"] == pytest.approx(
        1000 * (record.time_ms - record.checker_ms) / record.validity_calls)
    page = format_markdown(result, command="ptr-ompl bench ...")
    assert page.startswith(f"# Benchmark results: robot car {model} 20")
    assert "own time per validity call" in page and "cache hits" in page


class DiscScene(RobotScene):
    """A point in the unit square around a disc: a scene with no map (as the Panda's)."""

    kind = "disc"
    space_name = "RealVectorStateSpace(2), the unit square"
    units = "m"
    planner_range = None

    def make_space(self):
        space = ob.RealVectorStateSpace(2)
        space.setBounds(0.0, 1.0)
        return space

    def make_state_test(self):
        return lambda s: math.hypot(s[0] - 0.5, s[1] - 0.5) > 0.2

    def start_goal(self):
        return (0.1, 0.5), (0.9, 0.5)


def test_a_scene_without_a_map_runs_and_its_page_says_what_does_not_apply(monkeypatch, tmp_path):
    monkeypatch.setitem(ROBOT_KINDS, "disc", lambda world, args: DiscScene())
    monkeypatch.setattr(registry, "MAPLESS_KINDS", frozenset({"disc"}))
    result = run_benchmark(["map1"], trials=2, seed=0, methods=("PTR", "ropeShortcutPath", "perturbPath"),
                           robot="disc")
    assert list(result["maps"]) == ["disc"]
    entry = result["maps"]["disc"]
    assert entry["failures"] == 0 and entry["map"] is None and entry["units"] == "m"
    assert math.isnan(entry["optimal_length"]) and entry["taut_trials"] == 0
    for run in entry["runs"]:
        for record in run.methods.values():
            assert isinstance(record, PathRecord) and record.valid_exact and record.valid_own
    assert result["config"]["rope_delta_px"] == {"disc": None}
    page = format_markdown(result, command="ptr-ompl bench --robot disc")
    assert "--maps (robot disc brings its own world; --maps map1 was ignored)" in page
    assert "OMPL's default range instead" in page and "taut string" in page
    # every other output copes with a run that has no map
    write_csv(result, tmp_path / "r.csv")
    assert (tmp_path / "r.csv").read_text().count("\ndisc,") == 2 * 4            # trials x (RRT + 3 methods)
    log = format_ompl_log("disc", entry, result["config"])
    assert "robot disc in its own world (no map)" in log and "range = OMPL's default" in log
    written = write_figures(result, tmp_path / "fig")
    assert [p.name for p in written] == ["disc_scatter.png", "disc_calls.png"]


@pytest.mark.parametrize("robot", ["box 20 10", "car dubins 20", "car reeds 20"])
def test_the_batched_fine_recheck_agrees_with_ompls_discrete_validator(map1, robot):
    from ptr_ompl.benchmark.setups import make_setup

    setup = make_setup(map1, "discrete", 0.01, robot)
    scene = setup.scene
    assert scene.make_batch_test() is not None
    # OMPL's own check, one state at a time, on a space of its own at resolution 0.01 / 10
    si = ob.SpaceInformation(scene.make_space())
    si.setStateValidityChecker(scene.make_state_test())
    si.setStateValidityCheckingResolution(0.001)
    si.setup()
    write = state_writer(si.getStateSpace())

    def ompl_verdict(rows):
        a, b = si.allocState(), si.allocState()
        write(a, rows[0])
        ok = si.isValid(a)
        for row in rows[1:]:
            write(b, row)
            ok = ok and si.checkMotion(a, b)
            a, b = b, a
        return bool(ok)

    (x, y, _), goal = scene.start_goal()
    paths = [np.array([(x, y, 0.0), (x + 10, y, 0.0)]), np.array([(x, y, 0.0), goal]),
             np.array([(x, y, 0.0), (x + 20, y + 5, 0.8), (x + 40, y - 3, -0.4)]),
             np.array([(x, y, 0.0), (x, y + 40, 1.5)])]
    verdicts = [setup.recheck(rows, 10) for rows in paths]
    assert verdicts == [ompl_verdict(rows) for rows in paths]
    assert True in verdicts and False in verdicts


def test_panda_without_the_arm_extra_is_one_line_naming_it_and_exit_status_2():
    # pybullet blocked as if it were not installed: the bench must say which extra to install
    import subprocess
    import sys

    code = ("import sys; sys.modules['pybullet'] = None; from ptr_ompl.cli import main; "
            "sys.exit(main(['bench', '--robot', 'panda', '--trials', '1']))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    lines = [line for line in out.stderr.splitlines() if line.strip()]
    assert out.returncode == 2, out.stderr
    assert len(lines) == 1 and "pip install 'ptr-ompl[arm]'" in lines[0], out.stderr


@pytest.mark.parametrize("kind", ["panda", "rod"])
def test_mapless_kinds_take_no_map_and_refuse_extra_words(kind):
    with pytest.raises(ParameterError, match=kind):
        make_robot(None, [kind, "a", "b"])
    assert not registry.needs_map([kind])


def test_an_arm_that_cannot_reach_skips_that_map_and_says_so():
    result = run_benchmark(maps=["map1", "workcell"], trials=1, jobs=1, methods=["PTR"], robot=["arm", "3"])
    assert set(result["maps"]) == {"workcell"}
    assert "map1" in result["config"]["skipped_maps"] and "reach" in result["config"]["skipped_maps"]["map1"]
    with pytest.raises(StateSpaceError, match="map1"):
        run_benchmark(maps=["map1"], trials=1, jobs=1, methods=["PTR"], robot=["arm", "3"])
