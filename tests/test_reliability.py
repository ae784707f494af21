"""The premise of docs/reliability.md: OMPL's discrete validator jumps a thin wall that ptr_ompl's exact one catches.

(The trap itself, the long run and PTR's scaling are measured by ``python -m studies.reliability``:
studies/tests/test_reliability_study.py.)
"""

from ompl import util as ou

from ptr_ompl import PolygonMap
from worlds import discrete_space_information

ou.setLogLevel(ou.LogLevel.LOG_WARN)

RESOLUTION = 0.01       # OMPL's default validity-checking resolution (share of the maximum extent)


def test_discrete_validator_jumps_a_thin_wall_that_the_exact_test_catches():
    x0, x1 = 300.0, 301.0                           # a wall 1 px thick across the middle of a 600 px square
    world = PolygonMap(600, 600, [[(x0, 0), (x1, 0), (x1, 520), (x0, 520)]], (30, 30), (570, 570), step=30)
    si = discrete_space_information(world, RESOLUTION)
    step = RESOLUTION * si.getMaximumExtent()
    # a segment shorter than one sampling step is tested at its two ends only
    a, b = (x0 - step / 3, 300.0), (x1 + step / 3, 300.0)
    s1, s2 = si.allocState(), si.allocState()
    s1[0], s1[1] = a
    s2[0], s2[1] = b
    assert si.checkMotion(s1, s2)
    assert not world.segment_free(a, b)
    assert not world.simple_setup().getSpaceInformation().checkMotion(s1, s2)
