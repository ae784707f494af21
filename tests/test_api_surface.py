"""The public surface: one top-level name per operation, and every name that moved still imports, with a warning."""

import importlib
import warnings

import pytest

import ptr_ompl

# old top-level name -> (module of its home, name there)
MOVED = {
    "post_triangular_rewiring": ("ptr_ompl.algorithms", "post_triangular_rewiring"),
    "post_triangular_rewiring_batched": ("ptr_ompl.algorithms", "post_triangular_rewiring_batched"),
    "homotopic_shortest_path": ("ptr_ompl.algorithms", "homotopic_shortest_path"),
    "homotopic_shortest_path_length": ("ptr_ompl.algorithms", "homotopic_shortest_path_length"),
    "shortest_path_length": ("ptr_ompl.maps", "shortest_path_length"),
    "make_simple_setup": ("ptr_ompl.adapters", "make_simple_setup"),
    "PathPostProcessor": ("ptr_ompl.postprocessors", "PathPostProcessor"),
    "register_post_processor": ("ptr_ompl.postprocessors", "register_post_processor"),
    "RobotError": ("ptr_ompl.errors", "RobotError"),
    "RewireStats": ("ptr_ompl.algorithms", "Stats"),
    "SimplifyResult": ("ptr_ompl.algorithms", "Stats"),
}


def test_the_top_level_holds_one_name_per_operation():
    assert len(ptr_ompl.__all__) == len(set(ptr_ompl.__all__)) == 23
    for name in ptr_ompl.__all__:
        assert getattr(ptr_ompl, name) is not None
    assert not set(MOVED) & set(ptr_ompl.__all__)


@pytest.mark.parametrize("old", sorted(MOVED))
def test_a_moved_name_still_imports_with_a_warning_naming_its_home(old):
    module, name = MOVED[old]
    with pytest.warns(DeprecationWarning, match=f"ptr_ompl.{old} is deprecated"):
        value = getattr(ptr_ompl, old)
    assert value is getattr(importlib.import_module(module), name)


def test_a_current_name_gives_no_warning_and_an_unknown_one_an_attribute_error():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for name in ptr_ompl.__all__:
            getattr(ptr_ompl, name)
    with pytest.raises(AttributeError, match="no attribute 'nonesuch'"):
        ptr_ompl.nonesuch  # noqa: B018


def test_simplify_result_moved_in_the_subpackages_too():
    for module in ("ptr_ompl.postprocessors", "ptr_ompl.postprocessors.solution"):
        with pytest.warns(DeprecationWarning, match="SimplifyResult is deprecated"):
            assert getattr(importlib.import_module(module), "SimplifyResult") is ptr_ompl.Stats


def test_rewire_is_the_deprecated_name_of_shorten():
    world = ptr_ompl.PolygonMap(100, 100, [[(40, 40), (60, 40), (60, 60), (40, 60)]], start=(10, 50), goal=(90, 50))
    ss = world.simple_setup()
    si = ss.getSpaceInformation()
    points = [(10, 50), (30, 20), (50, 10), (70, 20), (90, 50)]
    a, b = ptr_ompl.path_from_array(si, points), ptr_ompl.path_from_array(si, points)
    ptr, other = ptr_ompl.PostTriangularRewiring(si), ptr_ompl.PostTriangularRewiring(si)
    with pytest.warns(DeprecationWarning, match=r"rewire\(path\) is deprecated: call shorten\(path\)"):
        old = other.rewire(b)
    assert ptr.shorten(a) is old is True
    assert ptr_ompl.path_to_array(a).tolist() == ptr_ompl.path_to_array(b).tolist()
