"""The package's layers (docs/architecture.md): each module imports only the layers below it; the studies stay
out of the wheel and out of the tests.

Read from the source with ``ast``, so a lazy import inside a function counts as much as one at the top.
"""

import ast
import re
import subprocess
import sys
import zipfile
from pathlib import Path

import ptr_ompl

ROOT = Path(ptr_ompl.__file__).resolve().parent        # the package as imported (installed, in CI)
REPO = Path(__file__).resolve().parents[1]             # the checkout: tests/, studies/, pyproject.toml
TESTS = REPO / "tests"
STUDIES = REPO / "studies"

# Lowest first. A module may import its own layer and the ones below it.
LAYERS = ["version", "errors", "deprecation", "algorithms", "maps", "adapters", "robots", "postprocessors", "plotting",
          "benchmark", "cli"]
TOP = {"__init__", "__main__"}          # the package's own entry points may import any layer

# The one upward import, on purpose: PolygonMap.simple_setup() builds an og.SimpleSetup with the
# OMPL glue, imported inside the method so that maps never need OMPL for geometry.
ALLOWED_UPWARD = {("ptr_ompl.maps.polygon_map", "ptr_ompl.adapters.setup")}


def module_name(path):
    parts = path.relative_to(ROOT.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def modules():
    return {module_name(p): p for p in sorted(ROOT.rglob("*.py"))}


def is_module(dotted):
    place = ROOT.parent.joinpath(*dotted.split("."))
    return place.with_suffix(".py").is_file() or (place / "__init__.py").is_file()


def imported_modules(name, path):
    """(imported module, the names taken from it) for every ptr_ompl import in the file."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.split(".")[0] == "ptr_ompl":
                names = [a.name for a in node.names]
                submodules = [n for n in names if is_module(f"{target}.{n}")]
                found += [(f"{target}.{n}", []) for n in submodules]
                rest = [n for n in names if n not in submodules]
                if rest:
                    found.append((target, rest))
        elif isinstance(node, ast.Import):
            found += [(a.name, []) for a in node.names if a.name.split(".")[0] == "ptr_ompl"]
    return found


def layer_of(name):
    parts = name.split(".")
    if len(parts) == 1:
        return None
    head = parts[1]
    if head in TOP:
        return None
    return LAYERS.index(head)


def test_every_module_belongs_to_a_layer():
    for name in modules():
        head = name.split(".")[1] if "." in name else "__init__"
        assert head in LAYERS or head in TOP, f"{name} is in no layer of {LAYERS}"


def upward_imports(found):
    """``(module, target)`` for every import of a layer above the module's own, in ``found`` ({name: path})."""
    upward = []
    for name, path in found.items():
        own = layer_of(name)
        if own is None:
            continue
        for target, _ in imported_modules(name, path):
            theirs = layer_of(target)
            if target == "ptr_ompl":
                upward.append((name, target))       # the package root imports every layer
            elif theirs is not None and theirs > own and (name, target) not in ALLOWED_UPWARD:
                upward.append((name, target))
    return upward


def private_imports(found):
    """``(module, target, name)`` for every ``_private`` name (or module) of ptr_ompl imported in ``found``."""
    leaks = []
    for name, path in found.items():
        for target, names in imported_modules(name, path):
            leaks += [(name, target, n) for n in names if n.startswith("_") and n != "__version__"]
            leaks += [(name, target, part) for part in target.split(".") if part.startswith("_")]
    return leaks


def test_each_layer_imports_only_the_layers_below_it():
    assert upward_imports(modules()) == []


def test_no_module_uses_another_modules_private_names():
    assert private_imports(modules()) == []


def test_no_two_modules_import_each_other():
    graph = {name: {t for t, _ in imported_modules(name, path)} for name, path in modules().items()}
    pairs = [(a, b) for a in graph for b in graph[a] if a < b and a in graph.get(b, ())
             and not (a == "ptr_ompl" or b == "ptr_ompl" or b.startswith(a + ".") or a.startswith(b + "."))]
    assert pairs == []


def test_import_ptr_ompl_stays_light():
    code = ("import sys, ptr_ompl; heavy = sorted(m for m in sys.modules if m.split('.')[0] in "
            "('matplotlib', 'tqdm', 'dask', 'distributed', 'pybullet') or m.startswith(('ptr_ompl.benchmark', "
            "'ptr_ompl.plotting', 'ptr_ompl.cli', 'ptr_ompl.robots'))); print(heavy)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=True)
    assert out.stdout.strip() == "[]"


def test_the_layer_test_sees_a_violation(tmp_path):
    # a planted module in the lowest pure layer: one import from below (allowed), one from above (a violation),
    # and one private name taken from another module
    planted = tmp_path / "planted.py"
    planted.write_text("from ..errors import ParameterError\n"
                       "from ..maps import PolygonMap\n"
                       "from ..maps.validation import _check_private\n", encoding="utf-8")
    found = {"ptr_ompl.algorithms.planted": planted}
    assert upward_imports(found) == [("ptr_ompl.algorithms.planted", "ptr_ompl.maps"),
                                     ("ptr_ompl.algorithms.planted", "ptr_ompl.maps.validation")]
    assert private_imports(found) == [("ptr_ompl.algorithms.planted", "ptr_ompl.maps.validation", "_check_private")]
    # the same imports, one layer up, break no rule but the private one
    found = {"ptr_ompl.adapters.planted": planted}
    assert upward_imports(found) == []
    assert len(private_imports(found)) == 1


# -- the studies: outside the wheel, outside the tests ----------------------------------------------------------

def python_files(folder):
    return sorted(p for p in folder.rglob("*.py") if "__pycache__" not in p.parts)


def study_imports(path):
    """The modules ``path`` imports that are a study (``studies``, ``studies.*``) or the old ``ptr_ompl.tools``."""
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and not node.level:
            names = [node.module or ""]
        elif isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        else:
            continue
        found += [n for n in names if n.split(".")[0] == "studies" or n.startswith("ptr_ompl.tools")]
    return found


def test_tests_import_no_study():
    found = {p.relative_to(REPO).as_posix(): study_imports(p) for p in python_files(TESTS)}
    assert len(found) > 30                          # the tests were read
    assert {path: names for path, names in found.items() if names} == {}


def test_study_imports_are_seen(tmp_path):
    planted = tmp_path / "planted.py"
    planted.write_text("import studies.se3_study\nfrom studies import worlds\nfrom ptr_ompl.tools.x import y\n"
                       "from ptr_ompl import load_map\n", encoding="utf-8")
    assert study_imports(planted) == ["studies.se3_study", "studies", "ptr_ompl.tools.x"]


def test_studies_use_no_private_name_of_ptr_ompl():
    found = {f"studies.{p.relative_to(STUDIES).with_suffix('').as_posix().replace('/', '.')}": p
             for p in python_files(STUDIES)}
    assert "studies.se3_study" in found
    assert private_imports(found) == []


def test_the_wheel_holds_the_package_and_no_study(tmp_path):
    from hatchling.builders.wheel import WheelBuilder

    (wheel,) = WheelBuilder(str(REPO)).build(directory=str(tmp_path), versions=["standard"])
    names = zipfile.ZipFile(wheel).namelist()
    assert "ptr_ompl/__init__.py" in names and "ptr_ompl/benchmark/run.py" in names
    assert "ptr_ompl/robots/panda.py" in names and "ptr_ompl/bundled_maps/map1.json" in names
    assert [n for n in names if n.startswith(("studies/", "ptr_ompl/tools/")) or "/studies/" in n] == []


def test_the_docs_name_studies_that_exist():
    docs = [REPO / "README.md", *sorted((REPO / "docs").glob("*.md")), STUDIES / "README.md"]
    text = {d.relative_to(REPO).as_posix(): d.read_text(encoding="utf-8") for d in docs}
    named = {(doc, m) for doc, t in text.items() for m in re.findall(r"python -m studies\.([a-z0-9_]+)", t)}
    assert len({m for _, m in named}) >= 7                  # every study is cited somewhere
    assert sorted((doc, m) for doc, m in named if not (STUDIES / f"{m}.py").is_file()) == []
    assert sorted(doc for doc, t in text.items() if "ptr_ompl.tools" in t) == []
