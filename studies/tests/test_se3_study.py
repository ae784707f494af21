"""``python -m studies.se3_study``: TautDropIn against OMPL's simplifiers in SE(3), the rod through a window."""

from studies import se3_study


def test_the_study_runs_one_trial_per_planner_and_prints_its_tables(capsys):
    assert se3_study.main(["--trials-rrt", "1", "--trials-rrtconnect", "1", "--seed", "0"]) == 0
    out = capsys.readouterr().out
    for planner in ("RRT", "RRTConnect"):
        assert f"### {planner}: 1 paths" in out
    rows = [line.split(" | ")[0] for line in out.splitlines()]
    assert rows.count("| simplifyMax") == 2 and rows.count("| TautDropIn") == 2
    assert rows.count("| median validity calls") == 2                          # a row of the targets table
    assert "| HomotopicShortestPath | refused (StateSpaceError)" in out        # it needs a polygon map
    assert out.count("met |") >= 8                                              # the four targets, twice


def test_the_study_refuses_bad_options_with_one_line(capsys):
    assert se3_study.main(["--trials-rrt", "-1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "must be >= 0" in err[0]
