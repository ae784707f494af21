"""studies.reliability: the trap's worlds and counts, the worst case of PTR's passes, the long run.

(The premise of the trap, OMPL's discrete validator jumping a thin wall that ptr_ompl's exact one
catches, is the library's: tests/test_reliability.py.)
"""

import re
import subprocess
import sys

import numpy as np
import pytest
from ompl import util as ou

from ptr_ompl import ParameterError, PostTriangularRewiring, Stats
from ptr_ompl.algorithms import post_triangular_rewiring
from ptr_ompl.adapters import path_from_array, path_to_array
from studies.reliability import SIMPLIFIERS, VALIDATORS, trap
from studies.scaling import dense_path, scaling
from studies.worlds import fan_world, plan_exact_path, thin_wall_world

ou.setLogLevel(ou.LogLevel.LOG_WARN)

LONGRUN_CYCLES = 300
LONGRUN_GROWTH_MIB = 20.0      # generous: the 10,000-cycle run measured in docs/reliability.md grows far less


def test_thin_wall_world_has_alternating_gaps():
    world = thin_wall_world(2.0, walls=4)
    assert len(world.obstacles) == 4
    assert [round(p.bounds[2] - p.bounds[0], 9) for p in world.obstacles] == [2.0] * 4
    assert [p.bounds[1] == 0.0 for p in world.obstacles] == [True, False, True, False]


def test_exact_validator_never_yields_a_colliding_segment():
    rows = trap(trials=2, seed=3, worlds=[thin_wall_world(1.0)], time_limit=5.0)
    assert {(r["validator"], r["method"]) for r in rows} == {(v, m) for v in VALIDATORS for m in SIMPLIFIERS}
    for row in rows:
        assert row["paths"] == 2
        assert 0.0 < row["length_ratio"] <= 1.0 + 1e-9
        if row["validator"] == "exact":
            assert row["bad_segments"] == row["bad_paths"] == 0, row
        assert row["bad_paths"] <= row["paths"] and row["bad_segments"] <= row["segments"]


@pytest.mark.parametrize("n", [10, 25, 40])
def test_fan_needs_n_minus_1_passes_and_meets_the_quadratic_bound(n):
    world, points = fan_world(n)
    xy = np.asarray(points)
    assert len(xy) == n
    assert world.segments_free(xy[:-1], xy[1:]).all()
    assert not world.segments_free(xy[:-3], xy[2:-1]).any()
    stats = Stats()
    kept = post_triangular_rewiring(list(range(n)), lambda i, j: world.segment_free(xy[i], xy[j]), stats=stats)
    assert kept == [0, n - 1]
    assert stats.passes == n - 1
    assert stats.checks == (n - 1) * (n - 2) // 2
    si = world.simple_setup().getSpaceInformation()
    path = path_from_array(si, xy)
    ptr = PostTriangularRewiring(si)
    assert ptr.shorten(path)
    assert path_to_array(path).tolist() == [list(points[0]), list(points[-1])]
    assert ptr.last_stats.passes == n - 1


def test_fan_refuses_sizes_too_small_for_its_geometry():
    with pytest.raises(ParameterError, match="fan size 5 must be an integer >= 10"):
        fan_world(5)


def test_dense_path_is_valid_and_dense():
    world = thin_wall_world(5.0)
    xy = plan_exact_path(world, time_limit=5.0)
    assert xy is not None
    dense = dense_path(world, xy, 500, np.random.default_rng(1))
    assert len(dense) >= 500
    assert world.path_free(dense)
    assert dense[0].tolist() == xy[0].tolist() and dense[-1].tolist() == xy[-1].tolist()


def test_scaling_routes_agree():
    rows = scaling(sizes=(100, 400), seed=2)
    assert len(rows) == 4
    for n in (100, 400):
        batched, serial = [r for r in rows if r["n"] == n]
        assert batched["kept"] == serial["kept"] >= 2
        assert serial["checks"] >= n - 2          # one pass tests every triangle at least once
        # the polygon route validates every input segment; the generic route only those kept (lazy validation)
        assert batched["input_checks"] == n - 1 and serial["input_checks"] <= serial["kept"] - 1


def test_longrun_keeps_memory_flat_and_leaks_nothing(study_cwd):
    run = subprocess.run([sys.executable, "-m", "studies.reliability", "longrun", "--cycles", str(LONGRUN_CYCLES)],
                         capture_output=True, text=True, timeout=600, cwd=study_cwd)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    assert "nanobind: leaked" not in run.stderr
    assert "'nanobind: leaked' lines on its stderr at exit: 0" in run.stdout
    summary = re.search(r"cycles (\d+), solved (\d+).*growth after the first sample (-?[\d.]+) MiB", run.stdout)
    assert summary, run.stdout
    assert int(summary.group(1)) == LONGRUN_CYCLES
    assert int(summary.group(2)) >= LONGRUN_CYCLES * 0.9
    assert float(summary.group(3)) < LONGRUN_GROWTH_MIB


@pytest.mark.parametrize("args", [["trap", "--trials", "0"], ["longrun", "--cycles", "-5"], ["nothing"]])
def test_bad_arguments_exit_2(args, study_cwd):
    run = subprocess.run([sys.executable, "-m", "studies.reliability", *args], capture_output=True, text=True,
                         timeout=120, cwd=study_cwd)
    assert run.returncode == 2
    assert "Traceback" not in run.stderr
