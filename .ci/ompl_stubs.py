"""Write the installed OMPL wheel's own stubs where mypy can read them (``build/ompl-stubs``).

The ompl wheel ships ``.pyi`` stubs (``ompl/_ompl/*.pyi``) but no ``py.typed``,
and ``base.pyi`` does not parse: a few generated signatures name a parameter
``from`` or ``lambda`` (Python keywords), and mypy stops at the first syntax
error. This copies the stubs unchanged except for those parameter names
(``from_``, ``lambda_``), adds the ``ompl.base``/``ompl.geometric``/... re-export
modules the wheel has as ``.py`` files, and checks every written stub parses.
``[tool.mypy] mypy_path`` points at the result, so ``ob.SpaceInformation``,
``og.PathGeometric``, ``ob.State``... are checked against OMPL's real signatures.

Run: ``python .ci/ompl_stubs.py`` (the venv's python: it reads the ompl it has), then ``mypy``.
"""

from __future__ import annotations

import ast
import importlib.util
import re
import shutil
import sys
from pathlib import Path

# A parameter named after a keyword: "(from: State" or ", lambda: float" in a def's parameter list.
_KEYWORD_PARAMETER = re.compile(r"(?:(?<=\()|(?<=, ))(from|lambda)(?=:)")
_SUBMODULES = ("base", "control", "geometric", "tools", "util")


def _fixed(text: str) -> str:
    return "\n".join(_KEYWORD_PARAMETER.sub(lambda m: m.group(0) + "_", line) if line.lstrip().startswith("def ")
                     else line for line in text.splitlines()) + "\n"


def write_stubs(out: Path) -> Path:
    """Write the stubs of the importable ``ompl`` into ``out/ompl``; return that folder."""
    spec = importlib.util.find_spec("ompl")
    if spec is None or not spec.submodule_search_locations:
        raise SystemExit("ompl_stubs: the ompl package is not installed in this interpreter")
    source = Path(next(iter(spec.submodule_search_locations))) / "_ompl"
    stubs = sorted(source.glob("*.pyi"))
    if not stubs:
        raise SystemExit(f"ompl_stubs: no .pyi stubs in {source}")
    target = out / "ompl"
    shutil.rmtree(target, ignore_errors=True)
    (target / "_ompl").mkdir(parents=True)
    written = []
    for stub in stubs:
        path = target / "_ompl" / stub.name
        path.write_text(_fixed(stub.read_text()))
        written.append(path)
    for name in _SUBMODULES:
        path = target / f"{name}.pyi"
        path.write_text(f"from ._ompl.{name} import *\n")
        written.append(path)
    path = target / "__init__.pyi"
    path.write_text("from . import " + ", ".join(f"{name} as {name}" for name in _SUBMODULES) + "\n")
    written.append(path)
    for path in written:
        try:
            ast.parse(path.read_text(), filename=str(path))
        except SyntaxError as error:
            raise SystemExit(f"ompl_stubs: {path}:{error.lineno} still does not parse: {error.msg}") from None
    return target


if __name__ == "__main__":
    root = Path(__file__).resolve().parent.parent
    print(write_stubs(Path(sys.argv[1]) if len(sys.argv) > 1 else root / "build" / "ompl-stubs"))
