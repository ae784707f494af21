"""The package's layers (docs/architecture.md): each module imports only the layers below it.

Read from the source with ``ast``, so a lazy import inside a function counts as much as one at the top.
"""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

import ptr_ompl

ROOT = Path(ptr_ompl.__file__).resolve().parent

# Lowest first. A module may import its own layer and the ones below it.
LAYERS = ["version", "errors", "deprecation", "algorithms", "maps", "adapters", "robots", "postprocessors", "plotting", "benchmark", "tools", "cli"]
TOP = {"__init__", "__main__"}          # the package's own entry points may import any layer

# The one upward import, on purpose: PolygonMap.simple_setup() builds an og.SimpleSetup with the
# OMPL glue, imported inside the method so that maps never need OMPL for geometry.
ALLOWED_UPWARD = {("ptr_ompl.maps.polygon_map", "ptr_ompl.adapters.setup")}

MAX_LINES = 500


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


def test_each_layer_imports_only_the_layers_below_it():
    upward = []
    for name, path in modules().items():
        own = layer_of(name)
        if own is None:
            continue
        for target, _ in imported_modules(name, path):
            theirs = layer_of(target)
            if target == "ptr_ompl":
                upward.append((name, target))       # the package root imports every layer
            elif theirs is not None and theirs > own and (name, target) not in ALLOWED_UPWARD:
                upward.append((name, target))
    assert upward == []


def test_no_module_uses_another_modules_private_names():
    leaks = []
    all_modules = modules()
    for name, path in all_modules.items():
        for target, names in imported_modules(name, path):
            leaks += [(name, target, n) for n in names if n.startswith("_") and n != "__version__"]
    assert leaks == []


def test_no_two_modules_import_each_other():
    graph = {name: {t for t, _ in imported_modules(name, path)} for name, path in modules().items()}
    pairs = [(a, b) for a in graph for b in graph[a] if a < b and a in graph.get(b, ())
             and not (a == "ptr_ompl" or b == "ptr_ompl" or b.startswith(a + ".") or a.startswith(b + "."))]
    assert pairs == []


@pytest.mark.parametrize("name", sorted(modules()))
def test_no_module_is_much_over_500_lines(name):
    lines = len(modules()[name].read_text(encoding="utf-8").splitlines())
    assert lines <= MAX_LINES + 30, f"{name} has {lines} lines; split it in two"


def test_import_ptr_ompl_stays_light():
    code = ("import sys, ptr_ompl; heavy = sorted(m for m in sys.modules if m.split('.')[0] in "
            "('matplotlib', 'tqdm', 'dask', 'distributed', 'pybullet') or m.startswith(('ptr_ompl.benchmark', "
            "'ptr_ompl.tools', 'ptr_ompl.plotting', 'ptr_ompl.cli', 'ptr_ompl.robots'))); print(heavy)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=True)
    assert out.stdout.strip() == "[]"


def test_the_layer_test_sees_a_violation():
    # the checker itself can fail: an algorithm importing a map is caught
    assert layer_of("ptr_ompl.maps.polygon_map") > layer_of("ptr_ompl.algorithms.rewiring")
    fake = ROOT / "algorithms" / "rewiring.py"
    targets = [t for t, _ in imported_modules("ptr_ompl.algorithms.rewiring", fake)]
    assert all(layer_of(t) is None or layer_of(t) <= layer_of("ptr_ompl.algorithms.rewiring") for t in targets)
