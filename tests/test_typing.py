"""The public API is typed: every function, method and property reachable from ``ptr_ompl.__all__`` and
from the ``__all__`` of ``ptr_ompl.algorithms``, ``ptr_ompl.maps`` and ``ptr_ompl.postprocessors``, the
homes docs/api.md names for the names that moved in 0.2 (``register_post_processor``, the pure
algorithms, ``Budget``).

Annotations are strings (``from __future__ import annotations``), so the test also resolves them
with ``typing.get_type_hints``: a misspelt name fails here, not only in mypy.
"""

import inspect
import typing
from pathlib import Path

import pytest
from ompl import base as ob
from ompl import geometric as og

import ptr_ompl
import ptr_ompl.algorithms
import ptr_ompl.maps
import ptr_ompl.postprocessors

# the top level first: a name it exports is walked under its top-level name
MODULES = (ptr_ompl, ptr_ompl.algorithms, ptr_ompl.maps, ptr_ompl.postprocessors)

# Annotations may name OMPL's modules by their usual aliases (maps import ``og`` only for type checking).
NAMESPACE = {"ob": ob, "og": og}


def _public_callables():
    """(qualified name, function) for every public function, and every method and property of a public
    class that ptr_ompl defines (``__init__`` included; inherited ones from OMPL or ``Exception`` not)."""
    found = {}
    for name, obj in ((name, getattr(module, name)) for module in MODULES for name in module.__all__):
        if inspect.isfunction(obj):
            found.setdefault(name, obj)
        elif inspect.isclass(obj):
            for cls in obj.__mro__:
                if not cls.__module__.startswith("ptr_ompl"):
                    continue
                for attr, value in vars(cls).items():
                    if attr.startswith("_") and attr != "__init__":
                        continue
                    if isinstance(value, property):
                        value = value.fget
                    elif isinstance(value, (classmethod, staticmethod)):
                        value = value.__func__
                    if inspect.isfunction(value):
                        found.setdefault(f"{name}.{attr}", value)
    return sorted(found.items())


PUBLIC = _public_callables()


def test_the_walk_finds_the_api():
    names = {name for name, _ in PUBLIC}
    # functions, constructors, methods, properties and classmethods, and names inherited from the base class
    for expected in ("load_map", "TautDropIn.__init__", "TautDropIn.rewire", "PostTriangularRewiring.rewire",
                     "PolygonMap.bounds", "PolygonMap.from_file", "PolygonValidityChecker.isValid",
                     "Stats.__init__", "register_post_processor", "Budget.grant", "taut_dropin", "check_clearance"):
        assert expected in names
    assert not any(name.startswith("PathError.") for name in names)     # Exception's methods are not ours


@pytest.mark.parametrize("name, function", PUBLIC, ids=[name for name, _ in PUBLIC])
def test_signature_is_annotated(name, function):
    signature = inspect.signature(function)
    parameters = list(signature.parameters.values())
    if "." in name:
        parameters = parameters[1:]                  # self or cls
    missing = [p.name for p in parameters if p.annotation is inspect.Parameter.empty]
    assert not missing, f"{name}: parameters without an annotation: {missing}"
    assert signature.return_annotation is not inspect.Signature.empty, f"{name}: no return annotation"
    hints = typing.get_type_hints(function, localns=NAMESPACE)
    assert set(hints) == {p.name for p in parameters} | {"return"}


def test_an_unannotated_function_is_caught():
    def bare(path, *, clearance=0.0):
        return path

    signature = inspect.signature(bare)
    assert [p.name for p in signature.parameters.values() if p.annotation is inspect.Parameter.empty] == \
        ["path", "clearance"]
    assert signature.return_annotation is inspect.Signature.empty


def test_the_package_ships_its_py_typed_marker():
    assert (Path(ptr_ompl.__file__).parent / "py.typed").is_file()
