"""Bounded fuzz of the map loader (tests/fuzz/fuzz_map_loader.py): MapError or a sound map, nothing else.

About 6 s in CI; set PTR_OMPL_FUZZ_SECONDS for a longer run. A RuntimeWarning
(GEOS or numpy overflowing on an extreme coordinate) fails the test too, and
so does a loader that refuses the valid maps the harness draws.
"""

import pytest

from fuzz import fuzz_map_loader
from fuzz.budget import fuzz_seconds


@pytest.mark.filterwarnings("error::RuntimeWarning")
def test_map_loader_raises_only_map_errors():
    rounds = fuzz_map_loader.run(fuzz_seconds(fuzz_map_loader.DEFAULT_SECONDS))
    assert set(rounds) == {"mutated dicts", "arbitrary JSON", "mutated files", "mutated images", "mutated ROS YAML"}
    assert min(rounds.values()) >= 1
    fuzz_map_loader.check_shares()      # enough valid maps were drawn, and loaded
