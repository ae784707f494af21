"""studies.targets pools a bench result as the page says: per-trial ratios, the medians, the 10x counts."""

import math

from ptr_ompl.benchmark.records import PathRecord, TrialRecord
from studies.targets import METHODS, pooled, row


def path(length, calls, time_ms, collides):
    return PathRecord(length=length, time_ms=time_ms, checker_ms=0.0, states=3, motion_checks=None,
                      validity_calls=calls, valid_exact=True, valid_own=True, collides_10x=collides)


def record(lengths, calls=None, times=None, collides=()):
    calls = calls or {m: 100 for m in METHODS}
    times = times or {m: 1.0 for m in METHODS}
    return {m: path(lengths[m], calls[m], times[m], m in collides) for m in METHODS}


def trial(k, solved, methods):
    return TrialRecord(trial=k, seed=k, status=6 if solved else 4, solved=solved, approximate=False,
                       graph_states=10, raw=path(20.0, 50, 1.0, False), raw_path_sha1=None,
                       homotopic_length=math.nan, methods=methods)


def result(*runs, unsolved=1):
    records = [trial(k, True, methods) for k, methods in enumerate(runs)]
    records += [trial(len(runs) + k, False, {}) for k in range(unsolved)]
    return {"maps": {"a": {"runs": records[:1]}, "b": {"runs": records[1:]}}}


def test_the_worst_trial_and_the_medians_are_pooled_over_the_maps():
    even = {m: 10.0 for m in METHODS}
    worse = dict(even, TautDropIn=15.0)
    runs = [record(even, collides=("simplifyMax",)) for _ in range(18)]
    runs.append(record(worse, collides=("TautDropIn",)))
    runs.append(record(even, calls=dict({m: 100 for m in METHODS}, TautDropIn=50),
                       times=dict({m: 1.0 for m in METHODS}, PTR=3.0)))
    figures = pooled(result(*runs))
    assert figures["solved"] == 20                      # the unsolved trial is left out
    assert figures["max"] == 1.5
    assert math.isclose(figures["p95"], 1.025)     # numpy's linear percentile, as the bench's: 1 + 0.05 x 0.5
    assert math.isclose(figures["mean"], (19 + 1.5) / 20)
    assert figures["inverse max"] == 1.0            # TautDropIn was never shorter than simplifyMax here
    assert math.isclose(figures["length"], (19 * 10 + 15) / 20 / 10)
    assert figures["calls"] == 1.0 and figures["time"] == 1.0     # medians: one trial does not move them
    assert figures["10x"] == "1 / 18"
    assert figures["PTR/rV time"] == 1.0
    cells = row("w", "RRT", figures)
    assert cells[:4] == ["w", "RRT", "20", "1.500"]


def test_a_world_with_no_solved_trial_has_empty_cells():
    figures = pooled(result(unsolved=3))
    assert figures == {"solved": 0}
    assert row("w", "RRT", figures)[2:4] == ["0", ""]


def test_the_inverse_maximum_is_the_trial_simplifymax_loses_by_most():
    even = {m: 10.0 for m in METHODS}
    figures = pooled(result(record(dict(even, TautDropIn=8.0)), record(dict(even, TautDropIn=12.0)), unsolved=0))
    assert math.isclose(figures["inverse max"], 1.25) and math.isclose(figures["max"], 1.2)
