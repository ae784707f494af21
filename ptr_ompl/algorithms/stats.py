"""What one post-processing call did: :class:`Stats`, the one stats record of ptr_ompl.

Every algorithm here fills a :class:`Stats` (``stats=`` keyword), every
post-processor keeps the one of its last call (``last_stats``) and
:func:`ptr_ompl.simplify_solution` returns it. Counts that only one method
has live in its typed ``extras`` (:class:`DropInCounts` for TautDropIn).

The two kinds of check are counted apart, each under its own name, because
they cost different things:

* ``checks``: motion checks, the segments tested (``si.checkMotion`` calls,
  exact segment tests of a polygon map, speculative batched ones included,
  TautDropIn's walks of a motion). ``max_checks`` budgets them.
* ``validity_calls``: the ``si.isValid`` calls ptr_ompl made itself
  (TautDropIn's every call; the input's states on the generic route; the new
  states the midpoint methods and VertexPulling test there before a motion). The
  calls OMPL's motion validator makes inside ``si.checkMotion`` are out of
  Python's reach and not counted here. ``max_calls`` budgets them.

>>> stats = Stats(method="PTR", checks=12, input_checks=9)
>>> stats.motion_checks
21
>>> stats
Stats(method='PTR', checks=12, input_checks=9)
>>> stats.extras is None
True
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

__all__ = ["Stats", "DropInCounts"]


@dataclass
class DropInCounts:
    """TautDropIn's own counts (``Stats.extras``): where its validity calls went and what its steps did.

    ``phase_calls`` maps a step (``"input"``, ``"jumps"``, ``"cuts"``,
    ``"gate"``) to the validity calls it made; ``blocked`` counts the motion
    tests that found an invalid state; ``cache_hits`` the state tests its
    cache answered (no call); ``sweeps`` and ``cuts`` the corner sweeps and
    the cuts taken; ``rounds`` the next rounds of steps 2-4 run (the cuts
    had not converged); ``gate_splits`` the pieces the final gate refused and
    split at a grid state, ``gate_restores`` the stretches it gave back to
    the path of the greedy jumps (step 2); ``fallback`` is True when the
    whole result is that path (or the input) because a longer one came out;
    ``validator_motions`` counts motions also handed to a motion validator of
    the user's (``si.checkMotion``).
    """

    phase_calls: dict = field(default_factory=dict)
    blocked: int = 0
    cache_hits: int = 0
    sweeps: int = 0
    cuts: int = 0
    rounds: int = 0
    gate_splits: int = 0
    gate_restores: int = 0
    fallback: bool = False
    validator_motions: int = 0


@dataclass(repr=False)
class Stats:
    """What one post-processing call did (every method, every field; 0 or empty where it does not apply).

    Attributes
    ----------
    method : str
        The post-processor's name (``"PTR"``, ...), set by the post-processor.
    changed : bool
        Whether the path changed.
    length_before, length_after : float
        The path's length (``path.length()``) before and after (NaN until the
        post-processor sets them).
    seconds : float
        Wall time of the call.
    passes : int
        Passes over the path, the final one that changed nothing included.
    checks : int
        Motion checks of the method's own work (what ``max_checks`` bounds).
    input_checks : int
        Motion checks spent validating the input path.
    validity_calls : int
        ``si.isValid`` calls ptr_ompl made itself (what ``max_calls`` bounds).
    test_calls : int
        Calls of the segment test: a vectorized call tests many segments.
    removed, inserted : int
        States deleted from the input, states inserted that it did not have.
    stopped : str
        The budget that ran out (``"max_checks"``, ``"max_calls"``,
        ``"max_time"``), ``""`` when none did.
    extras : DropInCounts or None
        The method's own counts (TautDropIn's), None for the others.
    """

    method: str = ""
    changed: bool = False
    length_before: float = math.nan
    length_after: float = math.nan
    seconds: float = 0.0
    passes: int = 0
    checks: int = 0
    input_checks: int = 0
    validity_calls: int = 0
    test_calls: int = 0
    removed: int = 0
    inserted: int = 0
    stopped: str = ""
    extras: DropInCounts | None = None

    def __repr__(self) -> str:
        """The fields that hold something (not their default), in order: a call's record stays one line."""
        shown = []
        for name, spec in self.__dataclass_fields__.items():
            value, default = getattr(self, name), spec.default
            unset = value == default or (isinstance(value, float) and isinstance(default, float)
                                         and math.isnan(value) and math.isnan(default))
            if not unset:
                shown.append(f"{name}={value!r}")
        return f"Stats({', '.join(shown)})"

    @property
    def motion_checks(self) -> int:
        """Every motion check of the call: ``checks + input_checks``."""
        return self.checks + self.input_checks

    @property
    def calls(self) -> int:
        """Deprecated (0.1): what ``RewireStats.calls`` was; use ``validity_calls`` or ``test_calls``."""
        warnings.warn("Stats.calls is deprecated: use validity_calls (si.isValid calls) or test_calls "
                      "(calls of the segment test)", DeprecationWarning, stacklevel=2)
        return self.validity_calls if self.extras is not None else self.test_calls
