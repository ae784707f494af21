"""studies.calibration: reproducible RRT trials, failure counting, the table and the command."""

import math
import re

import numpy as np
import pytest

from ptr_ompl import ParameterError, PolygonMap, load_map
from studies.calibration import (PAPER_RRT_LENGTH, MapCalibration, calibrate_map, format_table, main,
                                rrt_first_path)


def walled_goal_world():
    """The goal sits in a closed box: no exact path exists."""
    walls = [[(60, 60), (90, 60), (90, 65), (60, 65)], [(60, 85), (90, 85), (90, 90), (60, 90)],
             [(60, 65), (65, 65), (65, 85), (60, 85)], [(85, 65), (90, 65), (90, 85), (85, 85)]]
    return PolygonMap(100, 100, walls, (10, 10), (75, 75), step=10, name="walled")


def test_trial_is_reproducible_whatever_ran_before():
    world = load_map("map3")
    first = rrt_first_path(world, 7)
    rrt_first_path(world, 8)
    again = rrt_first_path(world, 7)
    assert first.exact and again.exact
    assert first.length == again.length


def test_trials_with_other_seeds_differ():
    world = load_map("map3")
    lengths = {rrt_first_path(world, s).length for s in range(4)}
    assert len(lengths) > 1


def test_exact_path_is_no_shorter_than_the_straight_line():
    world = load_map("map2")
    trial = rrt_first_path(world, 0)
    assert trial.exact and trial.time > 0
    assert trial.length >= math.dist(world.start, world.goal)


def test_no_exact_path_is_a_failure_with_nan_length():
    result = calibrate_map(walled_goal_world(), trials=2, time_limit=0.05)
    assert result.failures == 2
    assert np.isnan(result.lengths).all()
    assert result.target is None and math.isnan(result.deviation)
    assert "| walled | - | - | - | - | - |" in format_table([result])


def test_calibrate_map_collects_every_trial_against_the_paper():
    result = calibrate_map(load_map("map2"), trials=3, seed=4)
    assert result.name == "map2" and result.target == PAPER_RRT_LENGTH["map2"]
    assert result.lengths.shape == (3,) and result.times.shape == (3,) and result.failures == 0
    assert result.lengths[0] == rrt_first_path(load_map("map2"), 4).length
    assert result.deviation == pytest.approx(result.lengths.mean() / 969.0 - 1.0)


def test_table_row_formats_mean_deviation_and_times():
    result = MapCalibration("map1", np.array([1900.0, 2000.0]), np.array([0.010, 0.030]), 0, 1932.0)
    row = format_table([result]).splitlines()[-1]
    assert row == "| map1 | 1950 | 50 | 1950 | 1932 | +0.9% | 20 | 30 | 0/2 |"


@pytest.mark.parametrize("kwargs", [{"trials": 0}, {"trials": 2.5}, {"seed": -1}, {"seed": True},
                                    {"time_limit": 0}, {"time_limit": math.nan}])
def test_bad_options_raise(kwargs):
    with pytest.raises(ParameterError):
        calibrate_map(load_map("map3"), **{"trials": 1, **kwargs})


def test_command_prints_the_table_and_its_verdict(capsys):
    status = main(["--maps", "map2", "--trials", "2", "--seed", "1"])
    out = capsys.readouterr().out
    assert "seeds 1..2" in out
    row = next(line for line in out.splitlines() if line.startswith("| map2 |"))
    deviation = float(re.search(r"([+-]\d+\.\d)%", row).group(1))
    assert status == (0 if abs(deviation) <= 15 else 1)


def test_command_bad_seed_is_one_line_error(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["--maps", "map3", "--trials", "1", "--seed", "-3"])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err
    assert "seed -3" in err and "Traceback" not in err
