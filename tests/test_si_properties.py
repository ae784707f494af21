"""Every registered post-processor through ``si``, never the polygon fast path (issue 9).

On generated worlds where something stands between start and goal, each
post-processor that takes a generic ``si`` must return a path that is no
longer than its input (in ``si.distance``), valid under the very checkers it
was given (every state ``si.isValid``, every segment ``si.checkMotion``),
with the start and goal states' values kept bit for bit, and ``shorten()``
must say whether the path changed; the same again on its own result (where
"unchanged" answers come from). A post-processor that needs a polygon map
must refuse such an ``si`` with :class:`~ptr_ompl.errors.StateSpaceError`.

The spaces and checkers:

* ``R2-si``: a generated polygon world behind the bench's ``--checker si``: the
  map's exact state test and an exact Python motion validator that is not a
  ``PolygonMotionValidator``, so the polygon fast path stays off;
* ``R2-discrete``: the map's state test behind OMPL's discrete motion
  validator at a coarse resolution (``COARSE``: about 2.8 map units a step);

SE(2), SE(3), R^2 to R^7, chains of angles, Dubins and Reeds-Shepp spaces are in
``test_spaces_properties.py``.
"""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from ompl import util as ou

from ptr_ompl import POST_PROCESSORS, StateSpaceError
from ptr_ompl.benchmark.setups import make_setup
from worlds import (POLYGON_ONLY, SHARE_SAMPLE, Case, blocked_world, check_every_post_processor, check_hard,
                    discrete_space_information, property_settings, sample, seeded)

ou.setLogLevel(ou.LogLevel.LOG_NONE)

COARSE = 0.02               # R2-discrete: share of the map's extent (OMPL's default is 0.01)
EXAMPLES = 12


def r2_si_case(rng):
    world, points = blocked_world(rng)
    setup = make_setup(world, "si")
    setup.si.setup()            # as the bench's trial does before it solves (an si never set up is refused)
    return Case("R2-si", setup.si, points, setup)


def r2_discrete_case(rng):
    world, points = blocked_world(rng)
    return Case("R2-discrete", discrete_space_information(world, COARSE), points)


STRATEGIES = {
    "R2-si": seeded(r2_si_case),
    "R2-discrete": seeded(r2_discrete_case),
}


@pytest.mark.parametrize("kind", sorted(STRATEGIES))
@property_settings(EXAMPLES)
@given(data=st.data())
def test_every_post_processor_through_si(kind, data):
    check_every_post_processor(data.draw(STRATEGIES[kind], label="case"))


@pytest.mark.parametrize("kind", sorted(STRATEGIES))
def test_generated_cases_are_hard(kind):
    check_hard(kind, sample(STRATEGIES[kind], SHARE_SAMPLE))


def test_polygon_only_post_processors_are_the_known_ones():
    # A new post-processor that refuses a generic si must be listed in POLYGON_ONLY (and say so cleanly).
    case = r2_si_case(np.random.default_rng(0))
    refused = set()
    for name, cls in POST_PROCESSORS.items():
        try:
            cls(case.si)
        except StateSpaceError:
            refused.add(name)
    assert refused == POLYGON_ONLY
