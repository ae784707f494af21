"""Time budgets for the fuzz harnesses: short in CI, as long as you like on demand.

``PTR_OMPL_FUZZ_SECONDS`` sets the seconds each harness runs (CI's default
is a few seconds each, about 20 s in all); for example
``PTR_OMPL_FUZZ_SECONDS=600 pytest tests/test_fuzz_map_loader.py`` or
``python tests/fuzz/fuzz_postprocessors.py --seconds 3600``.

Round ``k`` of a run uses hypothesis seed ``PTR_OMPL_FUZZ_SEED + k``
(default base 0): every run, in CI or not, draws the same sequence, and a
failure prints the seed that reproduces it. Another base explores other
examples.
"""

from __future__ import annotations

import os
import time

from hypothesis import seed

FUZZ_SECONDS_ENV = "PTR_OMPL_FUZZ_SECONDS"
FUZZ_SEED_ENV = "PTR_OMPL_FUZZ_SEED"
EXAMPLES_PER_ROUND = 50


def fuzz_seconds(default):
    """The budget of one harness: ``$PTR_OMPL_FUZZ_SECONDS`` if set, else ``default``."""
    text = os.environ.get(FUZZ_SECONDS_ENV)
    if not text:
        return float(default)
    value = float(text)
    if not value > 0:
        raise ValueError(f"{FUZZ_SECONDS_ENV}={text!r} must be a number of seconds > 0")
    return value


def run_for(seconds, test):
    """Call a hypothesis test (with ``max_examples`` set) round after round until ``seconds`` pass.

    Round ``k`` runs with hypothesis seed ``$PTR_OMPL_FUZZ_SEED + k``, so the
    rounds draw different examples and a run is reproducible. The harnesses'
    settings turn off derandomization (which would repeat one round) and the
    example database. A failure raises at once with hypothesis' falsifying
    example. Returns the number of rounds run.
    """
    base = int(os.environ.get(FUZZ_SEED_ENV) or 0)
    deadline = time.monotonic() + seconds
    rounds = 0
    while rounds == 0 or time.monotonic() < deadline:
        seed(base + rounds)(test)
        test()
        rounds += 1
    return rounds


def shares(outcomes, target):
    """``(valid share, accepted share)`` of one generator's examples so far (a loader harness's ``OUTCOMES``)."""
    counts = outcomes[target]
    total = counts["accepted"] + counts["refused"]
    return (counts["must accept"] / total, counts["accepted"] / total) if total else (0.0, 0.0)


def check_shares(outcomes, minimums):
    """Raise AssertionError unless each generator in ``minimums`` made and loaded enough valid inputs."""
    for target, minimum in minimums.items():
        valid, accepted = shares(outcomes, target)
        assert valid >= minimum and accepted >= minimum, \
            f"{target}: {valid:.0%} valid, {accepted:.0%} accepted (minimum {minimum:.0%} each)"
