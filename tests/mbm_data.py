"""Where the MotionBenchMaker data of ``shared/outside/mbm-panda`` is: beside the repository, as CI lays it.

CI clones the repository into a folder with a copy of ``shared/`` beside it
(``../shared``); a git worktree may sit deeper (``/work/wt/NAME``), so the
repository root's ancestors are searched, nearest first. The tests that use
the data fail (never skip) when it is not there.
"""

from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RELATIVE = Path("shared") / "outside" / "mbm-panda"


def mbm_folder() -> Path:
    """The ``mbm-panda`` folder; AssertionError naming where it was looked for."""
    places = [base / RELATIVE for base in ROOT.parents]
    for place in places:
        if (place / "problems.tar.bz2").is_file():
            return place
    raise AssertionError("the MotionBenchMaker data (shared/outside/mbm-panda/problems.tar.bz2) is not beside the "
                         f"repository: looked in {', '.join(str(p) for p in places[:3])}")


MBM = mbm_folder()
PROBLEMS = MBM / "problems.tar.bz2"
SPHERE_URDF = MBM / "panda_spherized.urdf"
SRDF = MBM / "panda.srdf"
