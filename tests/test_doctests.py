"""Run the docstring examples of every ptr_ompl module (as installed) as tests.

Which modules carry doctests: those whose docstrings show ``>>>`` examples. By convention these are
the layers below OMPL, ``ptr_ompl.algorithms`` and ``ptr_ompl.maps`` (listed in
``DOCTEST_MODULES``); the OMPL-facing, benchmark and command-line modules need OMPL objects or
files and are covered by the tests instead (``docs/api.md`` and ``docs/cli.md`` hold their examples). A module whose source shows examples
must have every one of them collected and run: an example that doctest cannot find (a docstring lost to
a decorator, a module in a subpackage the runner does not walk) fails here instead of silently not running.
"""

import doctest
import importlib
import pkgutil
import re
from pathlib import Path

import pytest

import ptr_ompl

MODULES = sorted(m.name for m in pkgutil.walk_packages(ptr_ompl.__path__, "ptr_ompl.")
                 if not m.name.endswith("__main__"))
PROMPT = re.compile(r"^\s*>>> ", re.MULTILINE)        # a doctest example's first line
DOCTEST_MODULES = {
    "ptr_ompl.algorithms.rewiring", "ptr_ompl.algorithms.midpoint", "ptr_ompl.algorithms.subsequence",
    "ptr_ompl.algorithms.vertex_pulling", "ptr_ompl.algorithms.primitives", "ptr_ompl.algorithms.options",
    "ptr_ompl.algorithms.visibility_graph", "ptr_ompl.algorithms.taut_string", "ptr_ompl.algorithms.triangulation",
    "ptr_ompl.maps.polygon_map", "ptr_ompl.maps.validation", "ptr_ompl.maps.loading", "ptr_ompl.maps.optimum",
    "ptr_ompl.maps.raster",
}


def claimed_examples(module):
    """The ``>>>`` prompt lines in a module's source: the examples it claims to have."""
    return len(PROMPT.findall(Path(module.__file__).read_text(encoding="utf-8")))


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0, f"{result.failed} of {result.attempted} doctest examples failed in {name}"
    claimed = claimed_examples(module)
    assert result.attempted == claimed, f"{name} shows {claimed} examples in its source, doctest ran {result.attempted}"


def test_the_modules_meant_to_carry_doctests_do():
    claiming = {name for name in MODULES if claimed_examples(importlib.import_module(name))}
    assert claiming >= DOCTEST_MODULES, f"no examples in {sorted(DOCTEST_MODULES - claiming)}"


def test_installed_package_carries_its_maps():
    # Bundled maps must load from wherever ptr_ompl is imported (a wheel install has no maps/ beside it).
    from ptr_ompl.maps.loading import bundled_dir

    assert sorted(p.name for p in bundled_dir().glob("*.json")) == \
        ["doors.json"] + [f"map{i}.json" for i in range(1, 5)] + ["workcell.json"]
    assert sorted(p.name for p in (bundled_dir() / "images").iterdir()) == [
        f"{name}.{ext}" for name in ("floorplan", "maze") for ext in ("json", "pgm", "yaml")]
