"""How the studies' tests import: ``studies`` from its folder, ``ptr_ompl`` as installed (conftest.py)."""

import importlib.metadata
import json
import os
import subprocess
import sys
from pathlib import Path

import ptr_ompl
import studies

REPO = Path(__file__).resolve().parents[2]


def on_sys_path(folder, path):
    return any(entry and Path(entry).resolve() == folder for entry in path)


def editable_install_of(folder):
    """True if ptr_ompl is installed in editable mode from ``folder`` (pip's direct_url.json says so)."""
    try:
        url = json.loads(importlib.metadata.distribution("ptr_ompl").read_text("direct_url.json") or "{}")
    except importlib.metadata.PackageNotFoundError:
        return False
    return bool(url.get("dir_info", {}).get("editable")) and url.get("url") == folder.as_uri()


def test_the_checkout_root_is_on_sys_path_only_where_the_environment_puts_it():
    # in CI (no PYTHONPATH) ptr_ompl must come from the install; a developer's PYTHONPATH=$PWD, or an
    # editable install (pip install -e .) of this checkout, is their own choice
    assert [Path(p).resolve() for p in studies.__path__] == [REPO / "studies"]
    wanted = os.environ.get("PYTHONPATH", "").split(os.pathsep)
    chosen = on_sys_path(REPO, wanted) or editable_install_of(REPO)
    assert not on_sys_path(REPO, sys.path) or chosen
    if not chosen:
        assert Path(ptr_ompl.__file__).resolve().parent != REPO / "ptr_ompl"


def test_a_child_finds_studies_in_its_folder_and_ptr_ompl_where_this_process_does(study_cwd):
    code = "import ptr_ompl, studies.worlds; print(ptr_ompl.__file__)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=study_cwd, check=True,
                         timeout=120).stdout
    assert Path(out.strip()).resolve() == Path(ptr_ompl.__file__).resolve()
