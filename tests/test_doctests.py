"""Run the docstring examples of every ptr_ompl module (as installed) as tests."""

import doctest
import importlib
import pkgutil

import pytest

import ptr_ompl

MODULES = sorted(m.name for m in pkgutil.walk_packages(ptr_ompl.__path__, "ptr_ompl.")
                 if not m.name.endswith("__main__"))


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0, f"{result.failed} of {result.attempted} doctest examples failed in {name}"


def test_installed_package_carries_its_maps():
    # Bundled maps must load from wherever ptr_ompl is imported (a wheel install has no maps/ beside it).
    from ptr_ompl.maps.loading import bundled_dir

    assert sorted(p.name for p in bundled_dir().glob("*.json")) == [f"map{i}.json" for i in range(1, 5)]
