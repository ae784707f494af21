"""The bench on a problem set (``--robot panda --problems PATH --families ... --count N``) and the peers in the bench.

A small problem set is written from MotionBenchMaker's archive (``shared/outside/mbm-panda``, found by
tests/worlds.py): two box problems, and table_pick/0049, whose goal lies outside pybullet_data's joint 4
limit (0.0166 > 0.0) and must be reported and skipped.
"""

import sys
import tarfile

import pytest

from ptr_ompl.benchmark import run_benchmark
from ptr_ompl.benchmark.markdown import format_markdown
from ptr_ompl.benchmark.methods import PEER_METHODS, available_methods, check_methods, skip_reason
from ptr_ompl.benchmark.options import BenchOptions
from ptr_ompl.benchmark.peers import PEERS
from ptr_ompl.benchmark.report import format_tables, outcome_counts, pair_targets
from ptr_ompl.benchmark.setups import make_setup
from ptr_ompl.cli import main
from ptr_ompl.errors import ParameterError
from ptr_ompl.maps import PolygonMap

from worlds import MBM_PROBLEMS

METHODS = ["simplifyMax", "TautDropIn"]


@pytest.fixture(scope="module")
def problem_folder(tmp_path_factory):
    """``box_panda/`` with box 1 and 2, ``table_pick_panda/`` with table_pick 49 as its problem 1."""
    root = tmp_path_factory.mktemp("problems")
    wanted = {"box_panda/scene0001.yaml": "box_panda/scene0001.yaml",
              "box_panda/request0001.yaml": "box_panda/request0001.yaml",
              "box_panda/scene0002.yaml": "box_panda/scene0002.yaml",
              "box_panda/request0002.yaml": "box_panda/request0002.yaml",
              "table_pick_panda/scene0049.yaml": "table_pick_panda/scene0001.yaml",
              "table_pick_panda/request0049.yaml": "table_pick_panda/request0001.yaml"}
    with tarfile.open(MBM_PROBLEMS) as archive:
        for member in archive:
            tail = "/".join(member.name.split("/")[-2:])
            if tail in wanted:
                target = root / wanted[tail]
                target.parent.mkdir(exist_ok=True)
                target.write_bytes(archive.extractfile(member).read())
    assert len(list(root.rglob("*.yaml"))) == 6
    return root


@pytest.fixture(scope="module")
def problem_run(problem_folder):
    return run_benchmark(robot="panda", problems=problem_folder, planner="RRTConnect", methods=METHODS,
                         time_limit=5.0, seed=0, jobs=1)


def test_each_problem_is_one_trial_and_an_invalid_goal_is_reported_and_skipped(problem_run):
    config = problem_run["config"]
    assert list(problem_run["maps"]) == ["box"]                  # table_pick's one problem was skipped
    assert list(config["skipped_problems"]) == ["table_pick/0001"]
    assert "panda_joint4 = 0.0166" in config["skipped_problems"]["table_pick/0001"]
    assert config["families"] == {"box": ["box/0001", "box/0002"], "table_pick": ["table_pick/0001"]}
    runs = problem_run["maps"]["box"]["runs"]
    assert [(r.problem, r.trial, r.seed) for r in runs] == [("box/0001", 0, 0), ("box/0002", 1, 1)]
    assert all(r.solved for r in runs)
    for run in runs:
        for name in METHODS:
            record = run.path_record(name)
            assert record.ends_kept and record.valid_own and record.length <= run.raw.length, (run.problem, name)


def test_the_run_names_the_robot_model_and_its_joint_limits(problem_run):
    config = problem_run["config"]
    assert config["urdf"].endswith("franka_panda/panda.urdf") and config["srdf"] is None
    assert config["joint_limits"]["panda_joint4"][1] == 0.0        # pybullet_data's; the sphere model's is 0.0873
    assert any("held at 0.04" in note for note in config["scene_notes"])    # MBM's fingers at 0.065 do not fit
    page = format_markdown(problem_run, command="ptr-ompl bench --robot panda --problems X")
    assert "| panda_joint4 | -3.1416 | 0 |" in page and "franka_panda/panda.urdf" in page
    assert "* table_pick/0001: " in page and "## TautDropIn against simplifyMax, per family and pooled" in page
    assert "| box | TautDropIn | 2 / 2 |" in page
    assert "name them in `--methods`" in page                    # the peers did not run: how to get them
    worst = problem_run["maps"]["box"]["methods"]["TautDropIn"]["versus_simplifyMax"]["worst_problem"]
    assert worst in ("box/0001", "box/0002")
    assert "| box | TautDropIn | 2 | " in page and f"| {worst} |" in page  # the per-trial table names the problem
    assert "problem set" in format_tables(problem_run)


def test_outcome_counts_and_the_pair_targets_read_the_records(problem_run):
    runs = problem_run["maps"]["box"]["runs"]
    counts = outcome_counts(runs, METHODS)
    assert counts["RRT"]["solved"] == counts["TautDropIn"]["results"] == 2
    assert counts["TautDropIn"]["longer"] == counts["TautDropIn"]["ends_moved"] == 0
    targets = pair_targets(counts)
    ratio, met = targets["length_mean"]
    assert ratio == pytest.approx(counts["TautDropIn"]["length_mean"] / counts["simplifyMax"]["length_mean"])
    assert met == (ratio <= 1.0)
    moved = runs[0].path_record("TautDropIn")
    moved.ends_kept, moved.length = False, runs[0].raw.length * 2
    try:
        counts = outcome_counts(runs, METHODS)["TautDropIn"]
        assert counts["ends_moved"] == 1 and counts["longer"] == 1
    finally:
        moved.ends_kept = True


@pytest.mark.parametrize("kwargs, message", [
    ({"problems": "x"}, "--problems runs MoveIt problems for an arm: give --robot panda"),
    ({"problems": "x", "robot": "box 6 2"}, "not --robot box 6 2"),
    ({"families": "box"}, "--families applies to a problem set"),
    ({"count": 3}, "--count applies to a problem set"),
    ({"srdf": "p.srdf"}, "--srdf applies to a problem set"),
    ({"problems": "x", "robot": "panda", "count": 0}, "count 0 must be an integer >= 1"),
    ({"problems": "x", "robot": "panda", "families": ","}, "--families names no family"),
])
def test_bad_problem_set_options_raise_parameter_errors(kwargs, message):
    with pytest.raises(ParameterError, match=message):
        BenchOptions(**kwargs)


def test_families_are_read_from_commas_or_words():
    assert BenchOptions(robot="panda", problems="x", families="box,table_pick").families == ("box", "table_pick")
    assert BenchOptions(robot="panda", problems="x", families=["box", "cage,bookshelf_small"]).families == (
        "box", "cage", "bookshelf_small")


@pytest.mark.parametrize("argv, fragment", [
    (["--robot", "panda", "--problems", "PROBLEMS", "--trials", "3"], "--trials does not apply to --problems"),
    (["--robot", "panda", "--problems", "PROBLEMS", "--families", "cage"], "no family 'cage'"),
    (["--robot", "panda", "--problems", "PROBLEMS", "--maps", "map1"], "--maps does not apply to --problems"),
    (["--robot", "panda", "--problems", "no/such/set"], "no such problem set"),
])
def test_cli_problem_set_errors_are_one_line_and_exit_status_2(argv, fragment, problem_folder, capsys):
    argv = [str(problem_folder) if a == "PROBLEMS" else a for a in argv]
    assert main(["bench", *argv, "--jobs", "1"]) == 2
    err = capsys.readouterr().err
    assert fragment in err and len(err.strip().splitlines()) == 1


def test_the_peers_run_only_when_named():
    assert set(PEER_METHODS) <= set(available_methods())
    assert not set(PEER_METHODS) & set(check_methods(None, available_methods()))
    assert check_methods(["pyroboplan", "PTR"], available_methods()) == ("PTR", "pyroboplan")


def test_a_missing_peer_is_one_line_naming_the_extra(monkeypatch, capsys):
    # import pyroboplan (and the module the peer takes from it, which an earlier test may have imported) now
    # raises ImportError
    for module in ("pyroboplan", PEERS["pyroboplan"].module):
        monkeypatch.setitem(sys.modules, module, None)
    with pytest.raises(ParameterError, match=r"pip install 'ptr-ompl\[peers\]'"):
        BenchOptions(methods=["pyroboplan"])
    assert main(["bench", "--maps", "map3", "--trials", "1", "--methods", "pyroboplan"]) == 2
    assert "ptr-ompl[peers]" in capsys.readouterr().err


def test_a_peer_needs_joint_vectors():
    world = PolygonMap(100, 100, [], (10, 10), (90, 90), step=10)
    assert "joint vectors" in skip_reason(make_setup(world, robot="box 6 2"), "pybullet_planning")
    assert skip_reason(make_setup(world, checker="discrete"), "pybullet_planning") == ""


def test_the_peers_run_in_the_bench_through_the_counted_checker():
    world = PolygonMap(200, 200, [[(80, 0), (120, 0), (120, 150), (80, 150)]], (20, 20), (180, 20), step=20,
                       name="wall")
    result = run_benchmark([world], trials=2, seed=0, checker="discrete", methods=list(PEER_METHODS), jobs=1)
    assert set(result["config"]["peers"]) == set(PEER_METHODS)
    assert "shortcut_path" in result["config"]["peers"]["pyroboplan"]
    for run in result["maps"]["wall"]["runs"]:
        for name in PEER_METHODS:
            record = run.path_record(name)
            assert record is not None, (name, run.methods.get(name))
            assert record.validity_calls > 0 and record.motion_checks is None and record.ends_kept
    page = format_markdown(result, command="ptr-ompl bench")
    assert "| pyroboplan |" in page


def test_problem_sets_are_pickled_with_their_trials(problem_folder):
    import pickle

    from ptr_ompl.benchmark.run import ProblemSetRun

    options = BenchOptions(robot="panda", problems=str(problem_folder), methods=METHODS, families="box", count=1)
    tasks = ProblemSetRun(options).tasks(options)
    assert [t.problem.name for t in tasks] == ["box/0001"]
    again = pickle.loads(pickle.dumps(tasks[0]))
    assert again.problem == tasks[0].problem and again.seed == 0
