"""The post-processors: classes that change an ``og.PathGeometric`` in place, in the style of ``og.PathSimplifier``.

* :mod:`.base`: :class:`PathPostProcessor` (input checks, the polygon fast path,
  the in-place update) and the :data:`POST_PROCESSORS` registry.
* :mod:`.ptr`: :class:`PostTriangularRewiring`, the paper's method.
* :mod:`.interpolation`: :class:`MidpointInterpolation`,
  :class:`BidirectionalInterpolation` and :class:`VertexPulling`.
* :mod:`.taut_string`: :class:`HomotopicShortestPath`, the exact taut string.
* :mod:`.dropin`: :class:`TautDropIn`, for any ``si`` behind OMPL's discrete motion validator.
* :mod:`.solution`: :func:`simplify_solution`, one call in the place of ``ss.simplifySolution()``.

Importing this package registers every one of them.
"""

from .base import POST_PROCESSORS, PathPostProcessor, register_post_processor
from .ptr import PostTriangularRewiring
from .interpolation import BidirectionalInterpolation, MidpointInterpolation, VertexPulling
from .taut_string import HomotopicShortestPath
from .dropin import TautDropIn
from .solution import simplify_solution

__all__ = ["PathPostProcessor", "POST_PROCESSORS", "register_post_processor", "PostTriangularRewiring",
           "MidpointInterpolation", "BidirectionalInterpolation", "VertexPulling", "HomotopicShortestPath",
           "TautDropIn", "simplify_solution"]

from ..algorithms import Stats as _Stats  # noqa: E402
from ..deprecation import moved_names as _moved_names  # noqa: E402

__getattr__ = _moved_names(__name__, {
    "SimplifyResult": ("ptr_ompl.Stats (simplify_solution returns the post-processor's last_stats)", lambda: _Stats),
})
