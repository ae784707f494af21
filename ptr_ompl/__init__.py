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

from .errors import MapError, MoveItError, ParameterError, PathError, PtrOmplError, RobotError, StateSpaceError
from .algorithms import (
    Stats,
    homotopic_shortest_path,
    homotopic_shortest_path_length,
    post_triangular_rewiring,
    post_triangular_rewiring_batched,
)
from .maps import PolygonMap, bundled_map_names, load_map, shortest_path, shortest_path_length
from .adapters import (
    PolygonMotionValidator,
    PolygonValidityChecker,
    make_simple_setup,
    path_from_array,
    path_to_array,
    seed_ompl,
)
from .postprocessors import (  # importing the package registers every post-processor
    POST_PROCESSORS,
    BidirectionalInterpolation,
    HomotopicShortestPath,
    MidpointInterpolation,
    PathPostProcessor,
    PostTriangularRewiring,
    SimplifyResult,
    TautDropIn,
    VertexPulling,
    register_post_processor,
    simplify_solution,
)

from .version import __version__  # noqa: F401  (ptr_ompl.__version__)

__all__ = [
    "PtrOmplError", "MapError", "PathError", "ParameterError", "StateSpaceError", "RobotError", "MoveItError",
    "PolygonMap", "load_map", "bundled_map_names",
    "Stats", "post_triangular_rewiring", "post_triangular_rewiring_batched",
    "PolygonValidityChecker", "PolygonMotionValidator", "make_simple_setup",
    "path_to_array", "path_from_array", "seed_ompl",
    "shortest_path", "shortest_path_length",
    "homotopic_shortest_path", "homotopic_shortest_path_length", "HomotopicShortestPath",
    "MidpointInterpolation", "BidirectionalInterpolation", "VertexPulling", "TautDropIn",
    "PathPostProcessor", "PostTriangularRewiring", "POST_PROCESSORS", "register_post_processor",
    "simplify_solution", "SimplifyResult",
]

from .deprecation import moved_names as _moved_names  # noqa: E402

__getattr__ = _moved_names(__name__, {
    "RewireStats": ("ptr_ompl.Stats (the one stats record)", lambda: Stats),
})
