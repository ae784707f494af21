"""The typed benchmark record and the run's options: one schema read by every writer, options checked once."""

import argparse
import csv
import dataclasses
import json
import math

import pytest

from ptr_ompl import ParameterError, PolygonMap
from ptr_ompl.benchmark import run_benchmark, write_json
from ptr_ompl.benchmark.options import DEFAULT_BUDGETS, BenchOptions
from ptr_ompl.benchmark.records import MethodError, MethodSkipped, PathRecord, TrialRecord
from ptr_ompl.benchmark.report import summarize_budget, summarize_map, write_csv
from ptr_ompl.benchmark.run import add_arguments, read_json

METHODS = ("PTR", "reduceVertices", "TautDropIn", "HomotopicShortestPath")


def wall_world():
    return PolygonMap(200, 200, [[(80, 0), (120, 0), (120, 150), (80, 150)]], (20, 20), (180, 20), step=20,
                      name="wall")


def boxed_world():
    """The goal is walled in: no exact solution, so the trial is a failure."""
    ring = [[(140, 0), (200, 0), (200, 10), (140, 10)], [(140, 50), (200, 50), (200, 60), (140, 60)],
            [(140, 10), (150, 10), (150, 50), (140, 50)]]
    return PolygonMap(200, 60, ring, (20, 30), (180, 30), step=20, name="boxed")


@pytest.fixture(scope="module")
def result():
    # --checker si: HomotopicShortestPath is skipped, OMPL's methods' motion checks are counted; a sweep; a
    # map whose trials fail
    return run_benchmark([wall_world(), boxed_world()], trials=2, seed=3, methods=METHODS, checker="si",
                         budget=[20, None], time_limit=0.05, keep_paths=True)


def test_a_trial_is_a_typed_record_of_every_method(result):
    runs = result["maps"]["wall"]["runs"]
    assert all(isinstance(run, TrialRecord) and run.solved for run in runs)
    for run in runs:
        assert isinstance(run.raw, PathRecord) and run.raw.input_checks is None     # the planner keeps no stats
        assert list(run.methods) == result["config"]["methods"][1:] and set(run.methods) == set(METHODS)
        assert isinstance(run.methods["HomotopicShortestPath"], MethodSkipped)
        for name in ("PTR", "reduceVertices", "TautDropIn"):
            record = run.methods[name]
            assert isinstance(record, PathRecord) and record.valid_exact and record.valid_own
            assert record.length <= run.raw.length + 1e-9
        # what a method reports of itself comes from its Stats; OMPL's methods have none
        assert run.methods["reduceVertices"].input_checks is None and run.methods["PTR"].input_checks is not None
        assert run.methods["TautDropIn"].cache_hits is not None and run.methods["PTR"].cache_hits is None
        assert set(run.budget) == {"PTR", "TautDropIn"} and set(run.budget["PTR"]) == {"20", "none"}
        assert run.budget["PTR"]["20"].budget_stopped and not run.budget["PTR"]["none"].budget_stopped
        assert run.paths["raw"][0] == run.paths["PTR"][0] and run.paths["HomotopicShortestPath"] is None
    failed = result["maps"]["boxed"]["runs"]
    assert all(not run.solved and not run.methods and not run.budget for run in failed)
    assert all(math.isnan(run.homotopic_length) for run in failed)


def test_the_json_is_the_records_and_reads_back_into_them(result, tmp_path):
    write_json(result, tmp_path / "r.json")
    data = json.loads((tmp_path / "r.json").read_text())
    run = data["maps"]["wall"]["runs"][0]
    assert list(run) == [f.name for f in dataclasses.fields(TrialRecord) if f.name != "paths"]
    assert list(run["raw"]) == [f.name for f in dataclasses.fields(PathRecord)]
    assert run["methods"]["HomotopicShortestPath"] == {"skipped": result["maps"]["wall"]["runs"][0]
                                                       .methods["HomotopicShortestPath"].skipped}
    back = read_json(tmp_path / "r.json")
    for name in ("wall", "boxed"):
        original = result["maps"][name]["runs"]
        again = back["maps"][name]["runs"]
        assert all(isinstance(r, TrialRecord) for r in again)
        # the same records but the kept waypoints (the JSON has none); NaN (written as null) is NaN again
        assert json.dumps([r.to_dict() for r in again]) == json.dumps([r.to_dict() for r in original])
        assert all(r.paths is None for r in again)
        # and every summary made from them is the one the run made
        methods = result["config"]["methods"][1:]
        assert json.dumps(summarize_map(again, methods, result["maps"][name]["optimal_length"])) == \
            json.dumps(summarize_map(original, methods, result["maps"][name]["optimal_length"]))
        assert summarize_budget(again) == summarize_budget(original)
    assert math.isnan(back["maps"]["boxed"]["runs"][0].homotopic_length)


def test_from_dict_reads_every_kind_of_outcome():
    record = PathRecord(length=math.nan, time_ms=1.0, checker_ms=0.5, states=0, motion_checks=None,
                        validity_calls=4, valid_exact=False, valid_own=False, collides_10x=None)
    trial = TrialRecord(trial=2, seed=9, status=4, solved=False, approximate=False, graph_states=7, raw=record,
                        raw_path_sha1=None, homotopic_length=math.nan,
                        methods={"a": MethodError("ValueError: x"), "b": MethodSkipped("why")},
                        budget={"a": {"none": MethodError("E: y")}})
    text = json.dumps(trial.to_dict()).replace("NaN", "null")       # what write_json writes for NaN
    again = TrialRecord.from_dict(json.loads(text))
    assert again.methods == trial.methods and again.budget == trial.budget
    assert math.isnan(again.raw.length) and math.isnan(again.homotopic_length) and again.raw.validity_calls == 4


def test_the_csv_has_one_column_per_record_field_and_the_records_values(result, tmp_path):
    write_csv(result, tmp_path / "r.csv")
    rows = list(csv.DictReader((tmp_path / "r.csv").read_text(encoding="utf-8").splitlines()))
    header = list(rows[0])
    assert [f.name for f in dataclasses.fields(PathRecord)] == header[7:7 + len(dataclasses.fields(PathRecord))]
    assert "checks" not in header and "valid" not in header          # each field once, under one name
    wall = [row for row in rows if row["map"] == "wall"]
    assert len(wall) == 2 * (1 + len(METHODS))
    for row in wall:
        run = result["maps"]["wall"]["runs"][int(row["trial"])]
        record = run.raw if row["method"] == "RRT" else run.methods[row["method"]]
        if isinstance(record, MethodSkipped):
            assert row["skipped"] == record.skipped and row["length"] == ""
            continue
        assert float(row["length"]) == record.length and int(row["validity_calls"]) == record.validity_calls
        assert row["motion_checks"] == ("" if record.motion_checks is None else str(record.motion_checks))
    boxed = [row for row in rows if row["map"] == "boxed"]
    assert [row["method"] for row in boxed] == ["RRT", "RRT"]          # an unsolved trial: what planning cost
    assert all(row["length"] == "" and row["time_ms"] and row["validity_calls"] for row in boxed)


def test_options_are_checked_and_normalized_once():
    options = BenchOptions(methods=["TautDropIn", "PTR"], robot="box 6 2", budget=[300, None, 100], planner=None)
    assert options.methods == ("PTR", "TautDropIn") and options.robot == ("box", "6", "2")
    assert options.checker == "discrete" and options.planner == "RRT" and options.budget == (100, 300, None)
    # made again from its own fields (dataclasses.replace does), the options are the same
    assert dataclasses.replace(options) == options
    assert dataclasses.replace(options, resolution=0.05).resolution == 0.05
    assert BenchOptions(budget=True).budget == DEFAULT_BUDGETS and BenchOptions().budget == ()
    with pytest.raises(ParameterError, match="rope_delta -1"):
        BenchOptions(rope_delta=-1)
    with pytest.raises(ParameterError, match="resolution 2"):
        BenchOptions(resolution=2)
    with pytest.raises(ParameterError, match="budget 0"):
        BenchOptions(budget=[0])
    with pytest.raises(dataclasses.FrozenInstanceError):
        options.trials = 3      # type: ignore[misc]


def test_the_cli_and_run_benchmark_build_the_same_options():
    parser = add_arguments(argparse.ArgumentParser())
    args = parser.parse_args(["--trials", "3", "--seed", "4", "--methods", "PTR", "--budget", "50",
                              "--checker", "discrete", "--figures", "fig"])
    options = BenchOptions.from_args(args)
    assert options == BenchOptions(trials=3, seed=4, methods=["PTR"], jobs=args.jobs, budget=[50, None],
                                   checker="discrete", keep_paths=True)
    assert BenchOptions.from_args(parser.parse_args(["--budget"])).budget == DEFAULT_BUDGETS


def test_run_benchmark_takes_the_options_or_their_fields():
    options = BenchOptions(trials=1, seed=2, methods=["PTR"])
    given = run_benchmark([wall_world()], options)
    by_keywords = run_benchmark([wall_world()], trials=1, seed=2, methods=["PTR"])
    overridden = run_benchmark([wall_world()], options, seed=5)
    lengths = [r["maps"]["wall"]["runs"][0].methods["PTR"].length for r in (given, by_keywords, overridden)]
    assert lengths[0] == lengths[1] and given["config"]["seed"] == 2 and overridden["config"]["seed"] == 5
    assert overridden["maps"]["wall"]["runs"][0].seed == 5
    with pytest.raises(TypeError, match="trails"):
        run_benchmark([wall_world()], trails=3)
    with pytest.raises(ParameterError, match="options 20 must be a BenchOptions"):
        run_benchmark([wall_world()], 20)


def _path(length, calls=10, time_ms=1.0):
    from ptr_ompl.benchmark.records import PathRecord

    return PathRecord(length=length, time_ms=time_ms, checker_ms=0.0, states=3, motion_checks=None,
                      validity_calls=calls, valid_exact=True, valid_own=True, collides_10x=False)


def test_the_per_trial_comparison_sees_the_worst_trial_the_mean_hides():
    from ptr_ompl.benchmark.records import TrialRecord
    from ptr_ompl.benchmark.report import format_map_tables, summarize_map, versus_reference

    # 20 trials: the method ties simplifyMax on 19 and is 1.5x on trial 7; calls half, time double
    runs = [TrialRecord(trial=k, seed=k, status=6, solved=True, approximate=False, graph_states=5,
                        raw=_path(20.0), raw_path_sha1=None, homotopic_length=math.nan,
                        methods={"simplifyMax": _path(10.0, calls=40, time_ms=1.0),
                                 "TautDropIn": _path(15.0 if k == 7 else 10.0, calls=20, time_ms=2.0)})
            for k in range(20)]
    v = versus_reference(runs, "TautDropIn")
    assert v["trials"] == 20 and v["worst_trial"] == 7
    assert v["length_ratio_mean"] == pytest.approx(1.025) and v["length_ratio_max"] == pytest.approx(1.5)
    assert 1.0 < v["length_ratio_p95"] < 1.5               # numpy's linear percentile between the two largest
    assert (v["calls_ratio_median"], v["time_ratio_median"]) == (0.5, 2.0)
    entry = summarize_map(runs, ["simplifyMax", "TautDropIn"], 9.0)
    assert entry["methods"]["TautDropIn"]["versus_simplifyMax"] == v
    assert "versus_simplifyMax" not in entry["methods"]["simplifyMax"]
    assert "1.500      7" in format_map_tables("m", {**entry, "units": "px"})
    # no trial where both made a path: no comparison
    alone = [TrialRecord(trial=0, seed=0, status=6, solved=True, approximate=False, graph_states=5, raw=_path(20.0),
                         raw_path_sha1=None, homotopic_length=math.nan, methods={"TautDropIn": _path(10.0)})]
    assert versus_reference(alone, "TautDropIn") is None
