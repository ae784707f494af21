"""The record of one benchmark trial: the schema every writer of ``ptr-ompl bench`` reads.

A trial (:func:`~ptr_ompl.benchmark.trials.run_trial`) plans once and hands every
post-processor its own copy of the planner's raw path; what it found is one
:class:`TrialRecord`. The tables, the summaries and the paper's targets
(:mod:`~ptr_ompl.benchmark.report`), ``--markdown``, ``--csv``, ``--json``,
``--ompl-log`` and ``--figures`` all read these classes, and nothing else of a
trial. ``--json`` is their plain serialization (:meth:`TrialRecord.to_dict`,
NaN written as ``null``, the kept waypoints left out), and
:meth:`TrialRecord.from_dict` reads it back.

:class:`TrialRecord`, one per trial
    ``trial``
        The trial's index ``k`` in its map (a problem set's problem ``k``).
    ``seed``
        The trial's seed, ``seed + k`` (OMPL is seeded with ``seed + k + 1``).
    ``status``
        OMPL's ``PlannerStatus`` of the planner's run, as its integer value (6: exact solution,
        5: approximate, 4: timeout; :data:`PLANNER_STATUS_NAMES`).
    ``solved``
        The planner found an exact solution. Only then do the methods run: an approximate
        solution is a failure and never averaged in.
    ``approximate``
        The planner's only solution is approximate.
    ``graph_states``
        The vertices of the planner's graph (``PlannerData.numVertices``).
    ``raw``
        The planner's raw path, a :class:`PathRecord` (``time_ms`` is the planning time; with no
        path, ``length`` is NaN and ``states`` 0).
    ``raw_path_sha1``
        SHA-1 of the raw path's coordinates (float64, row by row): two runs made the same path iff
        these agree (None: no path).
    ``homotopic_length``
        The length of the raw path's taut string in the map (the shortest path of its homotopy
        class); NaN where a length is not a length in the map (an arm's angles), for a raw path
        that is not valid exactly, and when unsolved.
    ``methods``
        Every selected post-processor by name, in the order of the run's methods: a
        :class:`PathRecord`, or a :class:`MethodError` (it raised) or a :class:`MethodSkipped`
        (it cannot run on this setup). Empty when the trial is not solved.
    ``budget``
        The budget sweep (``--budget``): for each method that takes a count budget, its record at
        each budget value, keyed ``"30"``, ``"100"``, ..., ``"none"`` (unlimited). Empty without
        a sweep and when the trial is not solved.
    ``paths``
        The points drawn for the raw path (key ``"raw"``) and for each method's result (key: its
        name; None where it made none), as lists of ``[x, y]`` (a robot's: its scene's points, an
        arm's tip); None unless the run keeps them (``--figures``). Never written to the JSON.

:class:`PathRecord`, one per path (the raw path, each method's result)
    Measured by the bench, with one meaning for every method:

    ``length``
        ``path.length()`` in the space's distance (px, m, rad, ...).
    ``time_ms``
        The method's own wall time (the planner's: its planning time), milliseconds.
    ``checker_ms``
        The milliseconds of that time spent inside the state-validity test.
    ``states``
        The path's state count.
    ``motion_checks``
        The motion checks it spent: a Python motion validator's calls (``--checker exact``,
        ``si``) plus, for ptr_ompl's post-processors, their own count
        (``last_stats.motion_checks``: ``checks + input_checks``, the input's validation
        included) where they test segments past the validator. None where nobody can count:
        OMPL's ``DiscreteMotionValidator`` keeps its count out of Python's reach, so the planner's
        and OMPL's simplifiers' are None with ``--checker discrete``, ``raster`` and ``--robot``.
    ``validity_calls``
        The state-validity calls it caused, counted inside the run's checker (OMPL's motion
        validator's calls included): what a user's checker pays.
    ``valid_exact``
        The result is valid under the exact check: the polygon test of its segments; a robot's
        state test on the states OMPL's discrete validator tests at ``resolution / 100``.
    ``valid_own``
        The result is valid under the run's own checkers (``si.isValid`` on every state,
        ``si.checkMotion`` on every motion; these calls are not charged).
    ``collides_10x``
        The result collides when re-checked at ``resolution / 10`` (``discrete``, ``raster`` and
        robot runs); None under the exact checkers.

    Reported by the method itself, from its ``last_stats`` (a :class:`~ptr_ompl.Stats`); None for
    the planner and for methods that keep no stats (OMPL's simplifiers):

    ``input_checks``
        ``last_stats.input_checks``: the motion checks spent validating the input path.
    ``cache_hits``
        ``last_stats.extras.cache_hits`` (TautDropIn's :class:`~ptr_ompl.algorithms.stats.DropInCounts`):
        state tests its cache answered without a call; None for a method without that count.
    ``budget_stopped``
        ``last_stats.stopped`` is not empty: a ``max_checks``, ``max_calls`` or ``max_time``
        budget cut the run short.

:class:`MethodError` (``error``: the exception's type and message) and :class:`MethodSkipped`
(``skipped``: why the method cannot run here, e.g. HomotopicShortestPath without a polygon map) stand
in a trial's ``methods`` and ``budget`` for a method that produced no path.

>>> record = PathRecord(length=5.0, time_ms=0.2, checker_ms=0.1, states=2, motion_checks=3,
...                     validity_calls=0, valid_exact=True, valid_own=True, collides_10x=None)
>>> trial = TrialRecord(trial=0, seed=0, status=6, solved=True, approximate=False, graph_states=9,
...                     raw=record, raw_path_sha1="0" * 40, homotopic_length=5.0,
...                     methods={"PTR": record, "HomotopicShortestPath": MethodSkipped("needs a map")})
>>> TrialRecord.from_dict(trial.to_dict()) == trial
True
>>> trial.methods["HomotopicShortestPath"].skipped, trial.path_record("PTR").length
('needs a map', 5.0)
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, fields
from typing import Any, Union

__all__ = ["PLANNER_STATUS_NAMES", "PathRecord", "MethodError", "MethodSkipped", "Outcome", "TrialRecord"]

# OMPL's ompl::base::PlannerStatus values, in order (TrialRecord.status indexes this).
PLANNER_STATUS_NAMES = ("Unknown status", "Invalid start", "Invalid goal", "Unrecognized goal type", "Timeout",
                        "Approximate solution", "Exact solution", "Crash", "Abort", "Infeasible")


def _number(value):
    """A float field read back from JSON: ``null`` was NaN."""
    return math.nan if value is None else float(value)


@dataclass
class PathRecord:
    """What one path is and what it cost: the planner's raw path, or one method's result (module docstring)."""

    length: float
    time_ms: float
    checker_ms: float
    states: int
    motion_checks: int | None
    validity_calls: int
    valid_exact: bool
    valid_own: bool
    collides_10x: bool | None
    input_checks: int | None = None
    cache_hits: int | None = None
    budget_stopped: bool | None = None

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> PathRecord:
        """The record :func:`dataclasses.asdict` wrote (NaN read back from ``null``)."""
        values = dict(data)
        for key in ("length", "time_ms", "checker_ms"):
            values[key] = _number(values[key])
        return cls(**values)


@dataclass
class MethodError:
    """A method that raised in this trial: ``error`` is ``"TypeName: message"``."""

    error: str


@dataclass
class MethodSkipped:
    """A method that cannot run on this trial's setup: ``skipped`` says why."""

    skipped: str


Outcome = Union[PathRecord, MethodError, MethodSkipped]


def _outcome(data: dict[str, Any]) -> Outcome:
    if "error" in data:
        return MethodError(data["error"])
    if "skipped" in data:
        return MethodSkipped(data["skipped"])
    return PathRecord.from_dict(data)


@dataclass
class TrialRecord:
    """One trial: the planner's run and raw path, every method's outcome, the budget sweep (module docstring)."""

    trial: int
    seed: int
    status: int
    solved: bool
    approximate: bool
    graph_states: int
    raw: PathRecord
    raw_path_sha1: str | None
    homotopic_length: float
    methods: dict[str, Outcome] = field(default_factory=dict)
    budget: dict[str, dict[str, Outcome]] = field(default_factory=dict)
    paths: dict[str, list | None] | None = None

    def path_record(self, method: str) -> PathRecord | None:
        """``method``'s :class:`PathRecord` when it produced a path in this trial, else None."""
        record = self.methods.get(method)
        return record if isinstance(record, PathRecord) else None

    def to_dict(self) -> dict[str, Any]:
        """The record as plain dicts and lists (what ``--json`` writes), without the kept ``paths``."""
        data = asdict(self)
        del data["paths"]
        return data

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> TrialRecord:
        """The record :meth:`to_dict` wrote, read back (``null`` floats as NaN; ``paths`` as kept, if any)."""
        names = {f.name for f in fields(cls)}
        values = {key: value for key, value in data.items() if key in names}
        values["raw"] = PathRecord.from_dict(data["raw"])
        values["homotopic_length"] = _number(data["homotopic_length"])
        values["methods"] = {name: _outcome(record) for name, record in data.get("methods", {}).items()}
        values["budget"] = {name: {key: _outcome(record) for key, record in sweep.items()}
                            for name, sweep in (data.get("budget") or {}).items()}
        return cls(**values)
