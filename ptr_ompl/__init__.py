"""ptr_ompl: Post Triangular Rewiring and other path post-processors for OMPL.

The package is built in layers, each importing only the ones below it
(``docs/architecture.md``):

* :mod:`ptr_ompl.algorithms`: the pure algorithms (:func:`post_triangular_rewiring`, ...);
* :mod:`ptr_ompl.maps`: :class:`PolygonMap`, its file format, :func:`load_map`;
* :mod:`ptr_ompl.adapters`: the OMPL glue (exact checkers, path conversion, seeding);
* :mod:`ptr_ompl.postprocessors`: :class:`PostTriangularRewiring` and the others, on ``og.PathGeometric``;
* :mod:`ptr_ompl.robots` (the bench's scenes), :mod:`ptr_ompl.plotting`, :mod:`ptr_ompl.benchmark` and
  :mod:`ptr_ompl.cli` on top.

``import ptr_ompl`` loads the first four (and OMPL); the robot scenes, the benchmark and plotting load
only when imported. The studies behind the docs' figures are not in the package: ``studies/`` in the
repository.
"""

from .errors import MapError, ParameterError, PathError, PtrOmplError, StateSpaceError
from .algorithms import Stats
from .maps import PolygonMap, bundled_map_names, load_map, shortest_path
from .adapters import PolygonMotionValidator, PolygonValidityChecker, path_from_array, path_to_array, seed_ompl
from .postprocessors import (  # importing the package registers every post-processor
    POST_PROCESSORS,
    BidirectionalInterpolation,
    HomotopicShortestPath,
    MidpointInterpolation,
    PostTriangularRewiring,
    TautDropIn,
    VertexPulling,
    simplify_solution,
)

from .version import __version__  # noqa: F401  (ptr_ompl.__version__)

__all__ = [  # one name per operation; the rest lives in the subpackages (docs/api.md)
    "PtrOmplError", "MapError", "PathError", "ParameterError", "StateSpaceError",
    "PolygonMap", "load_map", "bundled_map_names", "shortest_path",
    "PolygonValidityChecker", "PolygonMotionValidator", "path_to_array", "path_from_array", "seed_ompl",
    "PostTriangularRewiring", "MidpointInterpolation", "BidirectionalInterpolation", "VertexPulling",
    "HomotopicShortestPath", "TautDropIn", "POST_PROCESSORS", "simplify_solution", "Stats",
]

from .deprecation import moved_names as _moved_names  # noqa: E402


def _from(module: str, name: str):
    def load():
        import importlib
        return getattr(importlib.import_module(module), name)
    return load


# The top-level names of 0.1 that now live in one subpackage only (or were replaced): they still import,
# for one release, with a DeprecationWarning naming the new home.
__getattr__ = _moved_names(__name__, {
    "RewireStats": ("ptr_ompl.Stats (the one stats record)", lambda: Stats),
    "SimplifyResult": ("ptr_ompl.Stats (simplify_solution returns the post-processor's last_stats)", lambda: Stats),
    "RobotError": ("ptr_ompl.errors.RobotError", _from("ptr_ompl.errors", "RobotError")),
    "post_triangular_rewiring": ("ptr_ompl.algorithms.post_triangular_rewiring (on an og.PathGeometric: "
                                 "ptr_ompl.PostTriangularRewiring)",
                                 _from("ptr_ompl.algorithms", "post_triangular_rewiring")),
    "post_triangular_rewiring_batched": ("ptr_ompl.algorithms.post_triangular_rewiring_batched",
                                         _from("ptr_ompl.algorithms", "post_triangular_rewiring_batched")),
    "make_simple_setup": ("PolygonMap.simple_setup()", _from("ptr_ompl.adapters", "make_simple_setup")),
    "shortest_path_length": ("ptr_ompl.maps.shortest_path_length", _from("ptr_ompl.maps", "shortest_path_length")),
    "homotopic_shortest_path": ("ptr_ompl.algorithms.homotopic_shortest_path (on an og.PathGeometric: "
                                "ptr_ompl.HomotopicShortestPath)",
                                _from("ptr_ompl.algorithms", "homotopic_shortest_path")),
    "homotopic_shortest_path_length": ("ptr_ompl.algorithms.homotopic_shortest_path_length",
                                       _from("ptr_ompl.algorithms", "homotopic_shortest_path_length")),
    "PathPostProcessor": ("ptr_ompl.postprocessors.PathPostProcessor",
                          _from("ptr_ompl.postprocessors", "PathPostProcessor")),
    "register_post_processor": ("ptr_ompl.postprocessors.register_post_processor",
                                _from("ptr_ompl.postprocessors", "register_post_processor")),
})
