"""TautDropIn's schedule: the numbers of its steps' rules, one frozen :class:`Schedule`, two instances.

:data:`METRIC` is the schedule of a metric space (R^n, SE(2), SE(3),
Reeds-Shepp, chains of SO(2)); :data:`NONMETRIC` the cheaper one of a space
without a metric (Dubins: ``isMetricSpace()`` is False), as OMPL's
``simplify`` branches on ``isMetricSpace()``. No user tunes them: the
post-processor picks one from the space, and the tests pass their own
(``dataclasses.replace(METRIC, long_tests=0)``). Each field's comment says why
it has its value. The step numbers are the shortcutter's
(:class:`~ptr_ompl.algorithms.taut_dropin.shortcutter.Shortcutter`): 1 input
states, 2 greedy galloping jumps, 3 corner cuts, 4 long shortcuts, 5 final gate.

>>> METRIC.max_sweeps, NONMETRIC.max_sweeps
(5, 0)
>>> Schedule(dense=-1)
Traceback (most recent call last):
...
ptr_ompl.errors.ParameterError: Schedule.dense -1 must be an integer >= 0
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, fields

from ...errors import ParameterError
from ..options import check_int

__all__ = ["Schedule", "METRIC", "NONMETRIC"]


@dataclass(frozen=True)
class Schedule:
    """How far each step of TautDropIn goes; the defaults are :data:`METRIC`'s.

    Counts are integers >= 0 (``known_slack`` >= 1), shares of a length and
    ``standoff`` (in validator steps) finite numbers >= 0, ``cache`` a bool;
    anything else raises :class:`~ptr_ompl.errors.ParameterError`.
    """

    # -- step 2, greedy galloping jumps
    dense: int = 1              # the jumps also run between the grid states of the input's motions, every this many:
                                # 1, every state, lets a jump start mid-segment, where an obstacle's shadow ends
    jump_bisections: int = 3    # rounds of bisection between the last free and the first blocked probe: each free
                                # probe costs its length, and the corner cuts recover what a coarser jump leaves
    known_slack: int = 4        # a backed-off jump takes a tested one up to 1/this of the jump further back (no new test)
    # -- step 3, corner cuts
    max_sweeps: int = 5         # corner sweeps at most: each sweep tests every corner again, and after the first few
                                # the gains are below `tolerance` anyway; five bounds the cost of a zig-zag input
    tolerance: float = 1e-3     # a corner sweep gaining less than this share of the length ends the cutting: a further
                                # sweep costs a motion test per corner for less than the length's 0.1%
    min_gain: float = 5e-4      # share of the length: a corner whose merge would gain less is left alone (its tests
                                # would cost more calls than the 0.05% it can give)
    bisections: int = 5         # rounds of bisection of a corner's cut: 2^-5 of the leg, finer than the standoff moves
    cut_gain: float = 1e-9      # share of the legs a cut must save to be tested (above rounding: a collinear cut saves 0)
    # -- step 4, long shortcuts
    long_tests: int = 128       # motions between vertices tested for a shortcut out of the homotopy class, largest
                                # saving first: a blocked one costs a few calls, so 128 stay cheap beside a path's walk
    long_gain: float = 0.05     # share of the length a long shortcut must save (less is tightening: left to the cuts;
                                # measured: results clipping a box corner 33/120 at 0.01, 10/120 at 0.05, 9/120
                                # without long shortcuts)
    # -- a second round of steps 2-4 over the cut path
    rounds: int = 2             # rounds of steps 2-4 at most. The cuts are local: where the greedy jumps committed to a
                                # winding route, cuts stall in its corners and more sweeps do not leave them (10-link
                                # chain, RRT, seed 0, trial 0: 1.194x simplifyMax's length, 1.172x with 20 sweeps);
                                # jumps again over the cut path's grid states give the cuts new corners (1.012x)
    round_gain: float = 5e-3    # share of the length the last corner sweep must still have gained for a next round:
                                # the cuts had not converged. Elsewhere a second round gains 0-1% at 0.2-0.6x the first
                                # round's calls (measured: every round run, 1.02x simplifyMax's calls on a Panda query
                                # that this rule leaves at 0.78x; at 1e-2 the chain's trial 0, 0.66%, is missed)
    round_bisections: int = 0   # the next round's jumps take the farthest free probe as it is (its cuts recover the
                                # rest): 3 rounds cost 1.04x simplifyMax's calls on the Panda query without the gate
    round_keep: float = 0.05    # share of the length a next round must save to be kept, else the path before it
                                # stands: its jumps run between states that already hug the obstacles, and their
                                # free motions graze corners no blocked probe warns of (the standoff test's box
                                # detours: 42/120 results clip with every round kept, 13/120 with one round)
    # -- the standoff (steps 2 and 3): a motion limited by a blocked one backs off
    margin: int = 1             # grid pieces it backs off at least: one piece is one validator step, the least that
                                # moves its states off the ones that just passed
    standoff: float = 0.5       # validator steps it keeps farther from the blocked state than the tight one: the
                                # checker's samples can miss a corner a tight motion clips between two of them. Needs
                                # a metric space (Heron's formula); elsewhere 0: the margin alone
    retries: int = 3            # backed-off positions a jump or cut tests, one grid piece apart, before it gives up
    max_backoff: int = 64       # grid steps a merge's outer probe goes at most
    # -- the walk
    cache: bool = True          # answers cached by the state's values: the pieces of a tested motion cut at its grid
                                # states (the cuts, the final gate) are then cache hits

    def __post_init__(self):
        for spec in fields(self):
            name, value = spec.name, getattr(self, spec.name)
            what = f"Schedule.{name}"
            if spec.type == "int":
                check_int(value, what, 1 if name == "known_slack" else 0)
            elif spec.type == "bool":
                if not isinstance(value, bool):
                    raise ParameterError(f"{what} {value!r} must be True or False")
            elif isinstance(value, bool) or not isinstance(value, numbers.Real) or not (
                    math.isfinite(value) and value >= 0.0):
                raise ParameterError(f"{what} {value!r} must be a finite number >= 0")


METRIC = Schedule()
"""The schedule of a metric space: every step, the standoff, the cache."""

# Where the space is no metric space (Dubins: no symmetry, no triangle inequality), a cheaper schedule. There a
# free motion costs its length and a Dubins curve between two states on the legs of a corner is a new curve,
# not a chord: the corner cuts cost 920-1080 validity calls a path (median, 10 RRT / RRTConnect paths) for a
# 17-27% shorter result, twice simplifyMax's whole run (562 / 640); the jumps' bisection rounds another
# 320-370. Without both (and with the long shortcuts) the result is still 4% shorter than simplifyMax's at
# 0.75-0.8x its calls (python -m studies.dropin_spaces --space dubins --trials 30 --seed 0). On the
# bench's paper maps with a 20 px radius it is 1.9-2.6% longer than simplifyMax's at 0.68-0.78x its calls, and one
# sweep of cuts made it shorter but at more calls than simplifyMax's (docs/results-spaces.md).
NONMETRIC = Schedule(
    rounds=1,             # no corner cuts to stall: a next round would be the jumps again, a walk of the path
    standoff=0.0,         # the standoff's distances to a line need a metric: the margin alone
    jump_bisections=0,    # the farthest free probe is taken as it is: each bisection round costs a free motion
    max_sweeps=0,         # no corner cuts (above)
    dense=2,              # jumps from every second grid state: half the candidate states to build and as short
                          # (measured: 51.7 / 57.1 against 51.8 / 57.5 with every state, RRT / RRTConnect)
    cache=False,          # no cache of answers: its hits come from walking pieces of tested motions again (the
                          # cuts, the gate), and without cuts they were 8% of the calls, while a key a state
                          # walked cost more CPU time than they saved: 0.87-0.88x the time without, at 1.08x
                          # the calls (8 RRT and 8 RRTConnect paths, interleaved in one process, least of 5 runs)
)
"""The schedule of a space without a metric (Dubins): no standoff, no corner cuts, no bisection of the jumps, no cache."""
