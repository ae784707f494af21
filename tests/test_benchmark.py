"""The benchmark: trial records, reproducibility across executors, summaries, tables and every output file."""

import csv
import json
import math
import os
import sqlite3
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ptr_ompl import ParameterError, PolygonMap, load_map
from ptr_ompl.benchmark.methods import OMPL_METHODS, available_methods, check_methods, default_methods, method_seed
from ptr_ompl.benchmark.records import PathRecord, TrialRecord
from ptr_ompl.benchmark.report import format_tables, map_targets, summarize_map
from ptr_ompl.benchmark import run_benchmark, write_json
from ptr_ompl.cli import main

FAST_METHODS = ("PTR", "reduceVertices", "ropeShortcutPath", "simplifyMax")
REQUIRED_KEYS = ("length_mean", "length_std", "time_ms_median", "time_ms_mean", "states_mean",
                 "motion_checks_mean", "valid_exact_fraction", "time_ratio_median")


def wall_world(name="wall"):
    """A small map with one wall: RRT needs a detour, so post-processors have something to shorten."""
    return PolygonMap(200, 200, [[(80, 0), (120, 0), (120, 150), (80, 150)],
                                 [(150, 60), (170, 60), (160, 90)]],
                      (20, 20), (180, 20), step=20, name=name)


def boxed_world():
    """The goal is free but walled in: RRT can only return an approximate solution."""
    ring = [[(140, 0), (200, 0), (200, 10), (140, 10)], [(140, 50), (200, 50), (200, 60), (140, 60)],
            [(140, 10), (150, 10), (150, 50), (140, 50)]]
    return PolygonMap(200, 60, ring, (20, 30), (180, 30), step=20, name="boxed")


def geometry(run):
    """Everything of a trial that must not depend on who ran it (no times: neither the method's nor the checker's)."""
    clocks = ("time_ms", "checker_ms")
    data = run.to_dict()
    methods = {name: {k: v for k, v in record.items() if k not in clocks} for name, record in data["methods"].items()}
    raw = {k: v for k, v in data["raw"].items() if k not in clocks}
    return run.paths, run.raw_path_sha1, raw, methods, run.homotopic_length


@pytest.fixture(scope="module")
def serial():
    return run_benchmark([wall_world()], trials=3, seed=5, methods=FAST_METHODS, keep_paths=True)


def test_result_has_the_documented_shape(serial, tmp_path):
    write_json(serial, tmp_path / "r.json")
    data = json.loads((tmp_path / "r.json").read_text())
    assert set(data) >= {"config", "maps"}
    entry = data["maps"]["wall"]
    assert entry["trials"] == 3 and entry["failures"] == 0
    assert entry["optimal_length"] > math.dist((20, 20), (180, 20))     # the wall forces a detour
    assert list(entry["methods"]) == ["RRT", *FAST_METHODS]
    for name, summary in entry["methods"].items():
        for key in REQUIRED_KEYS:
            assert isinstance(summary[key], (int, float)), (name, key)
        assert summary["valid_exact_fraction"] == 1.0
        assert summary["length_mean"] >= entry["optimal_length"] - 1e-6
    for name in FAST_METHODS:     # each method's time over RRT's in the same trial, median over the trials
        ratios = [run["methods"][name]["time_ms"] / run["raw"]["time_ms"] for run in entry["runs"]]
        assert entry["methods"][name]["time_ratio_median"] == pytest.approx(float(np.median(ratios)), rel=1e-12)
    assert "paths" not in json.dumps(data)                              # waypoints stay out of the JSON
    assert data["config"]["seed"] == 5 and data["config"]["trials"] == 3


def test_post_processors_never_lengthen_the_raw_path(serial):
    for run in serial["maps"]["wall"]["runs"]:
        for name, record in run.methods.items():
            assert isinstance(record, PathRecord), record
            assert record.length <= run.raw.length + 1e-9, name
            assert record.valid_exact
        assert run.paths["PTR"][0] == run.paths["raw"][0]
        assert run.paths["PTR"][-1] == run.paths["raw"][-1]


def test_trials_do_not_depend_on_what_ran_before(serial):
    # Trial k of a seed-5 run equals trial 0 of a seed-(5 + k) run, and a different selection
    # of methods leaves each method's result unchanged.
    alone = run_benchmark([wall_world()], trials=1, seed=7, methods=("simplifyMax", "reduceVertices"),
                          keep_paths=True)["maps"]["wall"]["runs"][0]
    third = serial["maps"]["wall"]["runs"][2]
    assert alone.paths["raw"] == third.paths["raw"]
    assert alone.paths["reduceVertices"] == third.paths["reduceVertices"]
    assert alone.paths["simplifyMax"] == third.paths["simplifyMax"]
    assert len({tuple(map(tuple, r.paths["raw"])) for r in serial["maps"]["wall"]["runs"]}) == 3


def test_process_pool_gives_the_same_paths_as_serial(serial):
    parallel = run_benchmark([wall_world()], trials=3, seed=5, methods=FAST_METHODS, keep_paths=True, jobs=2)
    assert parallel["config"]["executor"] == "ProcessPoolExecutor"
    for a, b in zip(serial["maps"]["wall"]["runs"], parallel["maps"]["wall"]["runs"]):
        assert geometry(a) == geometry(b)


def test_dask_executor_gives_the_same_paths_as_serial(serial, capsys):
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            result = run_benchmark([wall_world()], trials=3, seed=5, methods=FAST_METHODS, keep_paths=True,
                                   executor=client.get_executor(pure=False))
            for a, b in zip(serial["maps"]["wall"]["runs"], result["maps"]["wall"]["runs"]):
                assert geometry(a) == geometry(b)
            status = main(["bench", "--maps", "map3", "--trials", "1", "--methods", "PTR", "--jobs", "3",
                           "--dask", cluster.scheduler_address])
    assert status == 0
    assert "targets map3" in capsys.readouterr().out


def test_an_approximate_solution_is_a_failure_and_never_averaged():
    result = run_benchmark([boxed_world(), wall_world()], trials=2, methods=("PTR",), time_limit=0.05)
    boxed = result["maps"]["boxed"]
    assert boxed["failures"] == 2 and boxed["failed_trials"] == [0, 1]
    assert all(r.approximate and not r.solved for r in boxed["runs"])
    assert boxed["methods"]["PTR"]["trials"] == 0 and math.isnan(boxed["methods"]["RRT"]["length_mean"])
    assert result["maps"]["wall"]["failures"] == 0
    text = format_tables(result)
    assert "2 failure(s) (trials 0, 1)" in text and "== wall: 2 trials, 0 failure(s)" in text


def _record(length, time_ms, states, checks, **extra):
    return PathRecord(length=length, time_ms=time_ms, checker_ms=0.0, states=states, motion_checks=checks,
                      validity_calls=0, valid_exact=True, valid_own=True, collides_10x=None, **extra)


def _trial(k, solved, homotopic, raw, methods):
    return TrialRecord(trial=k, seed=k, status=6 if solved else 4, solved=solved, approximate=False, graph_states=0,
                       raw=raw, raw_path_sha1=None, homotopic_length=homotopic, methods=methods)


def test_summaries_and_targets_from_hand_made_trials():
    runs = [
        _trial(0, True, 80.0, _record(100.0, 10.0, 11, 50),
               {"PTR": _record(90.0, 0.2, 3, 15, input_checks=10), "other": _record(70.0, 1.5, 2, 4)}),
        _trial(1, True, 100.0, _record(120.0, 20.0, 21, 80),
               {"PTR": _record(100.0, 2.0, 4, 50, input_checks=20), "other": _record(110.0, 1.5, 2, 4)}),
        _trial(2, False, math.nan, _record(math.nan, 50.0, 0, 300), {}),
    ]
    entry = summarize_map(runs, ("PTR", "other"), optimal_length=50.0)
    rrt, ptr, other = (entry["methods"][k] for k in ("RRT", "PTR", "other"))
    assert entry["failures"] == 1 and rrt["trials"] == ptr["trials"] == 2
    assert rrt["length_mean"] == 110.0 and ptr["length_mean"] == 95.0
    assert ptr["length_pct_rrt"] == pytest.approx(100 * 95 / 110)
    assert ptr["length_pct_optimal"] == pytest.approx(190.0)
    assert ptr["length_std"] == pytest.approx(np.std([90, 100], ddof=1))
    assert ptr["time_ratio_median"] == pytest.approx((0.02 + 0.1) / 2)
    assert ptr["checks_per_waypoint_mean"] == pytest.approx((15 / 11 + 50 / 21) / 2)
    assert ptr["checks_per_waypoint_without_input_mean"] == pytest.approx((5 / 11 + 30 / 21) / 2)
    assert ptr["homotopic_gap_pct_mean"] == pytest.approx((12.5 + 0.0) / 2)
    assert other["below_homotopic_fraction"] == 0.5                  # 70 < 80: left the homotopy class
    assert entry["rrt_plus_ptr_time_ms_mean"] == pytest.approx((10.2 + 22.0) / 2)
    targets = map_targets(entry)
    assert targets["time_share"][0] == pytest.approx(1.1 / 15.0) and not targets["time_share"][2]
    assert targets["length_share"][2] and targets["checks_per_waypoint"][2]
    text = format_tables({"config": {"trials": 3, "seed": 0, "rope_delta": "x", "simplify_time": 0.0},
                          "maps": {"hand": entry}})
    other_row = next(line for line in text.splitlines() if line.startswith("other"))
    assert "beats PTR: shorter" in other_row and "faster" not in other_row
    assert "time 7.3% of RRT" in text and "NOT met" in text


def test_taut_columns_skip_trials_whose_raw_path_has_no_taut_string():
    # With --checker discrete a raw path may collide exactly: its taut string is NaN, and it must not
    # turn the whole column into NaN (it did) nor count as 'not below' in the <taut share.
    runs = [_trial(0, True, 80.0, _record(100.0, 10.0, 11, 50), {"other": _record(70.0, 1.5, 2, 4)}),
            _trial(1, True, math.nan, _record(120.0, 20.0, 21, 80), {"other": _record(110.0, 1.5, 2, 4)})]
    entry = summarize_map(runs, ("other",), optimal_length=50.0)
    other = entry["methods"]["other"]
    assert other["homotopic_gap_pct_mean"] == pytest.approx(100 * (70 / 80 - 1))
    assert other["below_homotopic_fraction"] == 1.0 and other["taut_trials"] == 1
    assert entry["homotopic_length_mean"] == 80.0 and entry["taut_trials"] == 1
    entry["units"] = "m"
    text = format_tables({"config": {"trials": 2, "seed": 0, "rope_delta": "x", "simplify_time": 0.0},
                          "maps": {"hand": entry}})
    assert "mean taut string of the raw paths 80.0 m (1 of 2 raw paths valid exactly)" in text
    assert "Path length (m)" in text and "px" not in text


def test_methods_are_checked_and_seeded_independently():
    names = available_methods()
    assert names[0] == "PTR" and set(OMPL_METHODS) <= set(names)
    assert check_methods(["simplifyMax", "PTR"], names) == ("PTR", "simplifyMax")
    with pytest.raises(ParameterError, match="'nope'"):
        check_methods(["nope"], names)
    with pytest.raises(ParameterError, match="always run"):
        check_methods(["RRT"], names)
    # a method's seed is the same in another interpreter (another str hash seed), and differs between
    # methods and between trials
    seeds = {(t, name): method_seed(t, name) for t in (3, 4) for name in ("PTR", "reduceVertices")}
    assert len(set(seeds.values())) == len(seeds)
    code = "from ptr_ompl.benchmark.methods import method_seed; print(method_seed(3, 'PTR'), method_seed(4, 'PTR'))"
    other = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                           env={**os.environ, "PYTHONHASHSEED": "12345"})
    assert other.stdout.split() == [str(seeds[3, "PTR"]), str(seeds[4, "PTR"])]


@pytest.mark.parametrize("kwargs, message", [
    ({"trials": 0}, "trials 0"), ({"seed": -1}, "seed -1"), ({"jobs": 0}, "jobs 0"),
    ({"time_limit": math.nan}, "time_limit nan"), ({"rope_delta": 0.0}, "rope_delta 0.0"),
    ({"seed": 2**32 - 2, "trials": 2}, "largest seed"), ({"methods": ["RRT*"]}, "'RRT\\*'"),
])
def test_bad_options_raise_parameter_errors(kwargs, message):
    with pytest.raises(ParameterError, match=message):
        run_benchmark([wall_world()], **kwargs)


def test_cli_writes_every_output_and_ompl_parses_the_log(tmp_path, capsys):
    map_file = tmp_path / "wall.json"
    wall_world().to_file(map_file)
    out = tmp_path / "out"
    status = main(["bench", "--maps", str(map_file), "map3", "--trials", "2", "--seed", "3",
                   "--methods", "PTR", "simplify", "--json", str(out / "r.json"), "--csv", str(out / "r.csv"),
                   "--ompl-log", str(out / "bench.log"), "--figures", str(out / "fig"),
                   "--markdown", str(out / "results.md")])
    printed = capsys.readouterr().out
    assert status == 0
    assert "Path length (px)" in printed and "targets wall:" in printed and "targets map3:" in printed
    result = json.loads((out / "r.json").read_text())
    assert list(result["maps"]) == ["wall", "map3"]

    rows = list(csv.DictReader((out / "r.csv").read_text(encoding="utf-8").splitlines()))
    assert len(rows) == 2 * 2 * 3                                  # maps x trials x (RRT, PTR, simplify)
    ptr_rows = [r for r in rows if r["map"] == "wall" and r["method"] == "PTR"]
    assert [float(r["length"]) for r in ptr_rows] == [run["methods"]["PTR"]["length"]
                                                     for run in result["maps"]["wall"]["runs"]]

    logs = [out / "bench.wall.log", out / "bench.map3.log"]
    database = tmp_path / "bench.db"
    script = Path(sys.executable).with_name("ompl_benchmark_statistics")
    subprocess.run([str(script), *map(str, logs), "-d", str(database)], check=True, capture_output=True)
    with sqlite3.connect(database) as db:
        assert db.execute("SELECT COUNT(*) FROM experiments").fetchone()[0] == 2
        planners = {name for (name,) in db.execute("SELECT name FROM plannerConfigs")}
        assert planners == {"geometric_RRT", "geometric_RRT+PTR", "geometric_RRT+simplify"}
        stored = db.execute(
            "SELECT runs.simplified_solution_length, runs.time, runs.solved FROM runs "
            "JOIN plannerConfigs ON runs.plannerid = plannerConfigs.id JOIN experiments "
            "ON runs.experimentid = experiments.id WHERE plannerConfigs.name = 'geometric_RRT+PTR' "
            "AND experiments.name LIKE '%wall' ORDER BY runs.id").fetchall()
        assert db.execute("SELECT optimal_length FROM experiments WHERE name LIKE '%wall'").fetchone()[0] == \
            pytest.approx(result["maps"]["wall"]["optimal_length"])
    runs = result["maps"]["wall"]["runs"]
    assert [row[0] for row in stored] == pytest.approx([r["methods"]["PTR"]["length"] for r in runs])
    assert [row[1] for row in stored] == pytest.approx([r["raw"]["time_ms"] / 1000 for r in runs])
    assert all(row[2] == 1 for row in stored)

    for name in ("wall_paths.png", "wall_scatter.png", "map3_paths.png", "map3_scatter.png"):
        assert (out / "fig" / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

    document = (out / "results.md").read_text()
    assert "ptr-ompl bench" in document and "seed 3" in document
    assert "| 591 (100%) | 529 (90%) |" in document                    # the paper's map3 numbers beside ours
    edited = document.replace("*To be written: what these numbers show, where PTR wins and loses, and why.*",
                              "Human text.")
    (out / "results.md").write_text(edited)
    assert main(["bench", "--maps", str(map_file), "--trials", "1", "--methods", "PTR", "--jobs", "1",
                 "--markdown", str(out / "results.md")]) == 0
    assert "Human text." in (out / "results.md").read_text()


@pytest.mark.parametrize("argv, fragment", [
    (["--trials", "0"], "trials 0 must be an integer >= 1"),
    (["--maps", "no-such-map"], "no-such-map"),
    (["--methods", "bogus"], "unknown method(s) 'bogus'"),
    (["--time-limit", "-1"], "time_limit -1.0"),
])
def test_cli_bad_input_is_one_line_and_exit_status_2(argv, fragment, capsys):
    assert main(["bench", *argv]) == 2
    err = capsys.readouterr().err
    assert fragment in err and len(err.strip().splitlines()) == 1


def test_cli_refuses_an_unwritable_output_before_running(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert main(["bench", "--maps", "map3", "--trials", "1", "--json", str(blocker / "r.json")]) == 2
    err = capsys.readouterr()
    assert "--json" in err.err and "Path length" not in err.out


def test_bundled_map_trial_is_valid_for_every_method():
    result = run_benchmark(["map2"], trials=1, seed=0)
    entry = result["maps"]["map2"]
    assert list(entry["methods"])[1:] == default_methods()   # the peers run only when named
    for name, summary in entry["methods"].items():
        assert summary["valid_exact_fraction"] == 1.0 and summary["errors"] == 0, name
        assert summary["length_mean"] >= entry["optimal_length"] - 1e-6, name
    assert entry["methods"]["PTR"]["length_mean"] <= entry["methods"]["RRT"]["length_mean"]
    assert entry["map"] == load_map("map2").to_dict()

