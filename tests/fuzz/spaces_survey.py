"""Which promise each post-processor breaks in each space family, on the share tests' fixed draws.

Run as a script: ``python tests/fuzz/spaces_survey.py [--draws N] [FAMILY ...]``
(from the repository root, with ``tests`` on ``PYTHONPATH``). For every family of
``test_spaces_properties.py`` it takes the same derandomized draws as the share
tests (``fixed_sample``, 20 by default) and runs :func:`worlds.check_post_processor`
for each post-processor, then prints how many draws kept every promise and, for
each broken one, how many broke it and the first draw that did. The test stops at
the first draw that fails; this counts them all (issue 16).
"""

from __future__ import annotations

import argparse
import collections
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import test_spaces_properties as spaces  # noqa: E402
from worlds import POLYGON_ONLY, check_post_processor  # noqa: E402

from ptr_ompl import POST_PROCESSORS  # noqa: E402

KINDS = (("invalid under", "an invalid motion"), ("invalid on", "an invalid state"),
         ("lengthened", "longer"), ("moved the start", "start moved"), ("moved the goal", "goal moved"),
         ("returned", "wrong bool"), ("refused", "wrong refusal"))


def broken_promise(name, message):
    """A short name of the promise an assertion message reports broken."""
    if not message.startswith(name):
        return "raised AssertionError: " + message
    return next((label for text, label in KINDS if text in message), message)


def survey(kind, draws):
    """Print, for family ``kind``, each post-processor's broken promises on ``draws`` fixed draws."""
    spaces.SHARE_SAMPLE = draws
    cases = spaces.fixed_sample(kind)
    tally, first = collections.Counter(), {}
    for index, case in enumerate(cases):
        for name in sorted(set(POST_PROCESSORS) - POLYGON_ONLY):
            try:
                check_post_processor(case, name)
                continue
            except AssertionError as error:
                what = broken_promise(name, str(error).split("\n")[0])
                detail = str(error).split("\n")[0]
            except Exception as error:  # noqa: BLE001 (a post-processor raising on a valid input is a finding)
                what, detail = f"raised {type(error).__name__}", str(error)
            tally[name, what] += 1
            first.setdefault((name, what), (index, case, detail))
    print(f"{kind}: {len(cases)} draws")
    for name in sorted(set(POST_PROCESSORS) - POLYGON_ONLY):
        broken = {what: n for (who, what), n in tally.items() if who == name}
        print(f"  {name}: " + (", ".join(f"{what} in {n}" for what, n in sorted(broken.items())) or "kept every promise"))
    for (name, what), (index, case, detail) in sorted(first.items()):
        print(f"  first: {name}, {what}: draw {index}, {case!r}: {detail}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("families", nargs="*", metavar="FAMILY", help=f"any of {', '.join(sorted(spaces.STRATEGIES))}")
    parser.add_argument("--draws", type=int, default=spaces.SHARE_SAMPLE)
    args = parser.parse_args(argv)
    unknown = set(args.families) - set(spaces.STRATEGIES)
    if unknown:
        parser.error(f"unknown families {sorted(unknown)}; choose from {sorted(spaces.STRATEGIES)}")
    for kind in args.families or sorted(spaces.STRATEGIES):
        survey(kind, args.draws)


if __name__ == "__main__":
    main()
