"""The drop-in case of the benchmark: --checker si|discrete, --robot, --planner, --budget, the new columns."""

import csv
import json

import pytest

from ptr_ompl import ParameterError, PolygonMap
from ptr_ompl.adapters import PolygonValidityChecker
from ptr_ompl.benchmark import run_benchmark
from ptr_ompl.benchmark.methods import budget_methods
from ptr_ompl.benchmark.records import PathRecord
from ptr_ompl.benchmark.report import format_tables
from ptr_ompl.benchmark.setups import check_planner, make_setup
from ptr_ompl.cli import build_parser, main

NEW_FIELDS = ("motion_checks", "validity_calls", "valid_own", "valid_exact", "collides_10x")
METHODS = ("PTR", "reduceVertices", "VertexPulling")


def wall_world(name="wall"):
    return PolygonMap(200, 200, [[(80, 0), (120, 0), (120, 150), (80, 150)]], (20, 20), (180, 20), step=20,
                      name=name)


def test_cli_parses_the_new_options():
    args = build_parser().parse_args(["bench", "--checker", "discrete", "--resolution", "0.005", "--robot", "6", "2",
                                      "--planner", "PRM", "--budget", "100", "300"])
    assert (args.checker, args.resolution, args.robot, args.planner, args.budget) == \
        ("discrete", 0.005, ["6", "2"], "PRM", [100, 300])
    args = build_parser().parse_args(["bench", "--budget"])
    assert args.budget == [] and args.checker is None and args.planner is None


@pytest.mark.parametrize("checker", ["si", "discrete"])
def test_si_and_discrete_runs_record_the_new_fields(checker):
    result = run_benchmark([wall_world()], trials=1, seed=2, methods=(*METHODS, "HomotopicShortestPath"),
                           checker=checker)
    assert result["config"]["checker"] == checker
    assert result["config"]["resolution"] == (0.01 if checker == "discrete" else None)
    run = result["maps"]["wall"]["runs"][0]
    assert run.solved
    for name in METHODS:
        record = run.methods[name]
        assert isinstance(record, PathRecord), (name, record)
        assert record.valid_own and record.length <= run.raw.length + 1e-9
        if name != "reduceVertices":
            assert record.motion_checks > 0                  # ptr_ompl's post-processors count their own
        assert (record.collides_10x is None) == (checker == "si")
    assert run.methods["PTR"].validity_calls > 0          # input validation calls si.isValid per state
    assert run.raw.validity_calls > 0
    if checker == "discrete":
        assert run.methods["reduceVertices"].motion_checks is None       # OMPL's validator keeps its count
        assert run.raw.motion_checks is None
    else:
        assert run.methods["reduceVertices"].motion_checks > 0
        assert all(run.methods[m].valid_exact for m in METHODS)
    assert "needs a polygon map" in run.methods["HomotopicShortestPath"].skipped
    text = format_tables(result)
    assert "not run: HomotopicShortestPath needs a polygon map" in text


def test_exact_mode_counts_validity_calls_and_keeps_todays_paths():
    result = run_benchmark([wall_world()], trials=1, seed=2, methods=("PTR",), keep_paths=True)
    run = result["maps"]["wall"]["runs"][0]
    assert result["config"]["checker"] == "exact" and run.raw.validity_calls > 0
    assert run.methods["PTR"].collides_10x is None and run.methods["PTR"].valid_own


def test_the_exact_checker_only_counts_around_ptr_omplss_polygon_checker():
    # the post-processors' checking core can tell that the checker in force tests exactly what the map says
    setup = make_setup(wall_world(), "exact")
    polygon = setup.checker.test.__self__
    assert isinstance(polygon, PolygonValidityChecker) and polygon.world is setup.world
    state = setup.si.allocState()
    answers = []
    for x, y in ((100, 50), (30, 50), (120, 150), (100, 199)):      # in the wall, free, its corner, above it
        state[0], state[1] = x, y
        answers.append(setup.checker.isValid(state))
        assert answers[-1] == setup.world.is_free((x, y))
    assert answers == [False, True, True, True] and setup.checker.calls == 4


@pytest.mark.parametrize("planner", ["RRTConnect", "PRM"])
def test_other_planners_run(planner):
    result = run_benchmark([wall_world()], trials=1, seed=0, methods=("PTR",), planner=planner, time_limit=5.0)
    assert result["config"]["planner_name"] == planner
    entry = result["maps"]["wall"]
    assert entry["failures"] == 0 and entry["methods"]["PTR"]["valid_exact_fraction"] == 1.0
    assert format_tables(result).count(f"{planner} (planning)") == 1


def test_an_unknown_planner_is_one_line_and_exit_status_2(capsys):
    with pytest.raises(ParameterError, match="RRTConnect"):
        check_planner("RRTfoo")
    assert main(["bench", "--maps", "map3", "--trials", "1", "--planner", "RRTfoo"]) == 2
    err = capsys.readouterr().err
    assert "unknown planner 'RRTfoo'" in err and len(err.strip().splitlines()) == 1


def test_robot_refuses_an_exact_checker():
    with pytest.raises(ParameterError, match="--robot"):
        run_benchmark([wall_world()], trials=1, robot=(6, 2), checker="si")
    with pytest.raises(ParameterError, match="robot"):
        run_benchmark([wall_world()], trials=1, robot=(6, -2))


def test_robot_runs_in_se2_and_keeps_start_and_goal():
    result = run_benchmark([wall_world()], trials=1, seed=1, methods=("PTR", "VertexPulling"),
                           robot=(6, 2), planner="RRTConnect", keep_paths=True, resolution=0.05)
    assert result["config"]["robot"] == "box 6 2" and result["config"]["checker"] == "discrete"
    assert result["config"]["state_space"] == "SE2StateSpace (a 6 x 2 px box)"
    run = result["maps"]["wall"]["runs"][0]
    assert run.solved
    for name in ("PTR", "VertexPulling"):
        record = run.methods[name]
        assert isinstance(record, PathRecord), record
        assert record.valid_own and record.validity_calls > 0 and record.motion_checks > 0
        assert run.paths[name][0] == pytest.approx([20, 20]) and run.paths[name][-1] == pytest.approx([180, 20])
        assert record.length <= run.raw.length + 1e-9


def test_json_and_csv_carry_the_new_columns(tmp_path, capsys):
    out = tmp_path / "out"
    wall_world().to_file(tmp_path / "wall.json")
    assert main(["bench", "--maps", str(tmp_path / "wall.json"), "--trials", "1", "--jobs", "1", "--checker",
                 "discrete", "--methods", "PTR", "reduceVertices", "--json", str(out / "r.json"),
                 "--csv", str(out / "r.csv"), "--figures", str(out / "fig"), "--budget", "50"]) == 0
    printed = capsys.readouterr().out
    assert "calls" in printed.splitlines()[0] or "resolution 0.01" in printed.splitlines()[0]
    data = json.loads((out / "r.json").read_text())
    assert data["config"]["budgets"] == [50, "none"]
    summary = data["maps"]["wall"]["methods"]["PTR"]
    assert summary["validity_calls_mean"] > 0 and summary["collides_10x_fraction"] is not None
    rows = list(csv.DictReader((out / "r.csv").read_text(encoding="utf-8").splitlines()))
    assert set(NEW_FIELDS) <= set(rows[0])
    assert all(r["validity_calls"] for r in rows)
    assert [r["motion_checks"] for r in rows if r["method"] == "reduceVertices"] == [""]
    for name in ("wall_scatter.png", "wall_calls.png", "wall_budget.png"):
        assert (out / "fig" / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_budget_sweep_runs_methods_that_take_max_checks():
    assert budget_methods(["PTR", "VertexPulling", "MidpointInterpolation", "BidirectionalInterpolation", "TautDropIn",
                           "HomotopicShortestPath", "reduceVertices"]) == \
        ["PTR", "VertexPulling", "MidpointInterpolation", "BidirectionalInterpolation", "TautDropIn"]
    result = run_benchmark([wall_world()], trials=2, seed=0, methods=("PTR",), budget=[1, None])
    entry = result["maps"]["wall"]
    sweep = entry["budget"]["PTR"]
    assert list(sweep) == ["1", "none"] and all(s["trials"] == 2 for s in sweep.values())
    # one check cannot finish PTR on an RRT path around the wall; unlimited is the plain PTR column
    assert sweep["1"]["stopped_fraction"] == 1.0 and sweep["none"]["stopped_fraction"] == 0.0
    assert sweep["none"]["length_mean"] == pytest.approx(entry["methods"]["PTR"]["length_mean"])
    assert sweep["1"]["length_mean"] >= sweep["none"]["length_mean"]
    assert sweep["1"]["valid_exact_fraction"] == 1.0
    runs = [r for r in entry["runs"] if r.solved]
    for run in runs:
        record = run.budget["PTR"]["1"]
        assert record.motion_checks == 1 + record.input_checks and record.budget_stopped


def test_raster_runs_check_one_pixel_per_state_on_image_maps_and_report_exact_validity():
    result = run_benchmark(["floorplan"], trials=1, seed=0, methods=("PTR", "TautDropIn"), checker="raster", jobs=2)
    assert result["config"]["checker"] == "raster" and result["config"]["resolution"] == 0.01
    run = result["maps"]["floorplan"]["runs"][0]
    assert run.solved
    for name in ("PTR", "TautDropIn"):
        record = run.methods[name]
        assert record.valid_own and record.validity_calls > 0
        assert isinstance(record.valid_exact, bool) and isinstance(record.collides_10x, bool)
    # the pixel lookup is a different checker from the exact one: it counts pixels, not geometry
    from ptr_ompl import load_map

    grid = load_map("floorplan").raster
    assert grid is not None and grid.occupied.shape == (240, 360)
    with pytest.raises(ParameterError, match="needs an image map"):
        run_benchmark([wall_world()], trials=1, methods=("PTR",), checker="raster")
