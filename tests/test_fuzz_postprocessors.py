"""Bounded fuzz of the post-processors (tests/fuzz/fuzz_postprocessors.py), in a subprocess.

The harness touches OMPL, whose stale state views segfault instead of
raising: in a child process a crash fails this test (with the signal named)
instead of killing pytest. About 8 s in CI; PTR_OMPL_FUZZ_SECONDS sets it.
The harness reports the share of examples processed (not refused); refusing
every path, or a generator that stops making valid ones, fails it.
"""

import re
import signal
import subprocess
import sys
from pathlib import Path

from fuzz import fuzz_postprocessors
from fuzz.budget import fuzz_seconds

HARNESS = Path(fuzz_postprocessors.__file__)
STARTUP_ALLOWANCE = 120.0      # the child's imports and its last round on a loaded machine


def test_post_processors_raise_only_project_errors_and_never_crash():
    seconds = fuzz_seconds(fuzz_postprocessors.DEFAULT_SECONDS)
    run = subprocess.run([sys.executable, str(HARNESS), "--seconds", str(seconds)], capture_output=True, text=True,
                         timeout=seconds + STARTUP_ALLOWANCE)
    if run.returncode < 0:
        raise AssertionError(f"the fuzz harness died of {signal.Signals(-run.returncode).name}:\n{run.stderr[-4000:]}")
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-6000:]
    counts = re.search(r"examples (\d+): processed (\d+) .* must process (\d+) ", run.stdout)
    assert counts, run.stdout[-2000:]
    total, processed, valid = map(int, counts.groups())
    assert total >= 50, run.stdout[-2000:]
    assert valid >= fuzz_postprocessors.MIN_VALID_SHARE * total, run.stdout[-2000:]
    assert processed >= fuzz_postprocessors.MIN_PROCESSED_SHARE * total, run.stdout[-2000:]
    assert "nanobind: leaked" not in run.stderr
