"""The OMPL glue: polygon maps behind OMPL's checkers, safe path conversion, seeding.

* :mod:`.validators`: :class:`PolygonValidityChecker` and the exact
  :class:`PolygonMotionValidator`, and how to find the map behind an ``si``.
* :mod:`.paths`: checks of a path's states and numpy conversion.
* :mod:`.setup`: :func:`seed_ompl` and :func:`make_simple_setup`.
* :mod:`.spaces`: what a state space offers (:func:`space_traits`), reading and writing its states.
* :mod:`.core`: :class:`CheckingCore`, the one checking core every post-processor goes through.
* :mod:`.counting`: :class:`CountingValidityChecker`, the one counting, timed validity checker.
"""

from .core import CheckingCore
from .counting import CountingValidityChecker
from .paths import check_path_states, path_from_array, path_to_array, read_planar_path
from .setup import MAX_SEED, make_simple_setup, map_bounds, seed_ompl
from .spaces import (SpaceTraits, require, rows_valid, space_traits, state_key, state_reader, state_writer,
                     states_valid)
from .validators import PolygonMotionValidator, PolygonValidityChecker, polygon_map_of, polygon_validator_of

__all__ = [
    "PolygonValidityChecker", "PolygonMotionValidator", "polygon_validator_of", "polygon_map_of",
    "check_path_states", "read_planar_path", "path_to_array", "path_from_array",
    "MAX_SEED", "seed_ompl", "map_bounds", "make_simple_setup",
    "CheckingCore", "CountingValidityChecker",
    "SpaceTraits", "space_traits", "state_reader", "state_writer", "state_key", "require", "rows_valid", "states_valid",
]
