"""The studies' tests: ``studies`` comes from its folder, ``ptr_ompl`` from wherever it is installed.

The repository root holds both ``studies/`` and the checkout's ``ptr_ompl/``. With the root on
``sys.path`` ahead of site-packages, these tests would import the checkout's ``ptr_ompl`` and hide a
missing install step (CI installs with ``pip install ".[test]"``, not editable). So nothing here puts the
root on ``sys.path``: the package ``studies`` is registered from its own folder, by location, and a child
process runs ``python -m studies.NAME`` in a folder that holds a link to ``studies/`` and nothing else
(:func:`study_cwd`).

Neither ``studies/`` nor this folder has an ``__init__.py`` (``studies`` is a namespace package): pytest
imports a folder's ``__init__.py`` with the folder's parent put first on ``sys.path``, which for
``studies/`` is the root; without one it puts only this folder there, for the test modules.
"""

import importlib.machinery
import importlib.util
import sys
from pathlib import Path

import pytest

STUDIES = Path(__file__).resolve().parents[1]


def _register_studies():
    if "studies" in sys.modules:
        return
    spec = importlib.machinery.ModuleSpec("studies", None, is_package=True)
    spec.submodule_search_locations = [str(STUDIES)]
    sys.modules["studies"] = importlib.util.module_from_spec(spec)


_register_studies()


@pytest.fixture
def study_cwd(tmp_path):
    """A folder to run ``python -m studies.NAME`` in: a link to ``studies/``, no ``ptr_ompl``."""
    (tmp_path / "studies").symlink_to(STUDIES, target_is_directory=True)
    return tmp_path
