"""``python -m studies.dropin_spaces``: TautDropIn against simplifyMax on the same paths, in the study's spaces."""

import pytest

from studies import dropin_spaces


@pytest.mark.parametrize("kind", ["dubins", "se2"])
def test_the_study_compares_both_methods_on_the_same_paths(kind):
    rows = dropin_spaces.run(kind, 1, 0, planners=("RRTConnect",), repeats=1)
    records = {method: recs for _, method, recs in rows}
    assert set(records) == {"simplifyMax", "TautDropIn"}
    assert len(records["simplifyMax"]) == len(records["TautDropIn"]) == 1, rows
    mine, theirs = records["TautDropIn"][0], records["simplifyMax"][0]
    assert mine["calls"] > 0 and theirs["calls"] > 0       # counted in the study's own checker
    # every phase of TautDropIn's calls is tallied: the phases add up to its calls
    assert sum(mine["phases"].values()) == mine["calls"], mine
    assert "TautDropIn" in dropin_spaces.format_rows(rows)
