"""Bounded fuzz of the MoveIt loader (tests/fuzz/fuzz_moveit_loader.py): MoveItError or sound data, nothing else.

About 8 s in CI; set PTR_OMPL_FUZZ_SECONDS for a longer run. A RuntimeWarning fails the test too, and so
does a loader that refuses the valid scenes, requests and archives the harness draws.
"""

import pytest

from fuzz import fuzz_moveit_loader
from fuzz.budget import fuzz_seconds


@pytest.mark.filterwarnings("error::RuntimeWarning")
def test_moveit_loader_raises_only_moveit_errors():
    rounds = fuzz_moveit_loader.run(fuzz_seconds(fuzz_moveit_loader.DEFAULT_SECONDS))
    assert set(rounds) == {"scenes", "requests", "arbitrary YAML", "archives", "pybullet"}
    assert min(rounds.values()) >= 1
    fuzz_moveit_loader.check_shares()       # enough valid inputs were drawn, and loaded
    assert fuzz_moveit_loader.OUTCOMES["pybullet"]["accepted"] >= 1
