"""The notebooks in examples/notebooks: stored without outputs, and they run top to bottom in a fresh kernel.

Each notebook runs in its own Jupyter kernel (nbclient, as ``jupyter nbconvert
--execute`` or nbmake would run it), with the notebook's folder as working
directory. A cell that raises fails the test with the cell's traceback; so
does anything a cell writes to stderr (an OMPL warning, a leaked-object
report, a Python warning), which a reader would see as noise. The one known
exception is pybullet's build banner ("pybullet build time: ..."), which its C
library prints when it is imported and nothing can turn off: that line alone is
dropped (``tests/known_noise.py``).
"""

from pathlib import Path

import nbclient      # the 'test' extra installs nbclient, nbformat and ipykernel (the kernel)
import nbformat
import pytest

from known_noise import without_known_noise

NOTEBOOK_DIR = Path(__file__).resolve().parent.parent / "examples" / "notebooks"
NOTEBOOKS = sorted(NOTEBOOK_DIR.glob("*.ipynb"))
EXPECTED = {"arm_shelf.ipynb", "compare_simplifiers.ipynb", "reproduce_paper.ipynb"}
CELL_TIMEOUT = 600  # seconds per cell; the slowest cell takes well under a minute, the machine is shared
KERNEL = "python3"


def test_the_notebooks_are_there():
    assert EXPECTED <= {p.name for p in NOTEBOOKS}


def notebook_writes_figure(path):
    return "PTR_OMPL_FIGURE" in path.read_text(encoding="utf-8")


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_is_stored_without_outputs(path):
    notebook = nbformat.read(path, as_version=4)
    nbformat.validate(notebook)
    for index, cell in enumerate(notebook.cells):
        if cell.cell_type == "code":
            assert cell.outputs == [] and cell.execution_count is None, \
                f"{path.name}: cell {index} was saved with its outputs; clear them before committing"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_runs_top_to_bottom(path, tmp_path, monkeypatch):
    # a notebook that writes a figure for the docs writes it here instead (the kernel inherits the environment)
    monkeypatch.setenv("PTR_OMPL_FIGURE", str(tmp_path / f"{path.stem}.png"))
    notebook = nbformat.read(path, as_version=4)
    client = nbclient.NotebookClient(notebook, timeout=CELL_TIMEOUT, kernel_name=KERNEL,
                                     resources={"metadata": {"path": str(path.parent)}})
    client.execute()          # raises CellExecutionError, with the cell and its traceback, if a cell fails
    assert not (notebook_writes_figure(path) and not (tmp_path / f"{path.stem}.png").exists())
    code_cells = [cell for cell in notebook.cells if cell.cell_type == "code"]
    assert code_cells and all(cell.execution_count for cell in code_cells)
    for index, cell in enumerate(notebook.cells):
        for output in cell.get("outputs", []):
            if output.output_type == "stream" and output.name == "stderr" and without_known_noise(output.text):
                pytest.fail(f"{path.name}: cell {index} wrote to stderr:\n{output.text}")


def test_only_pybullets_banner_is_dropped_from_stderr():
    text = "pybullet build time: Jan 29 2025 23:17:20\nWarning: something\npybullet build time: soon\n"
    assert without_known_noise(text) == "Warning: something\npybullet build time: soon\n"
    assert without_known_noise("pybullet build time: Jan  9 2025 03:07:00") == ""
