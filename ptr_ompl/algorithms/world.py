"""What the two exact geometric algorithms read of a world: a protocol that :class:`~ptr_ompl.maps.PolygonMap` meets.

The algorithms may not import the maps (``docs/architecture.md``), so
:mod:`.visibility_graph` and :mod:`.taut_string` type their ``world`` with
this structural interface; mypy checks that a ``PolygonMap`` passed to them has it.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import numpy as np
import shapely
from numpy.typing import ArrayLike, NDArray

__all__ = ["PolygonWorld"]


class PolygonWorld(Protocol):
    """A polygon world: its closed free region, exact segment tests, a start, a goal and a name."""

    @property
    def name(self) -> str | None: ...

    @property
    def start(self) -> tuple[float, float]: ...

    @property
    def goal(self) -> tuple[float, float]: ...

    @property
    def free_region(self) -> shapely.Geometry: ...

    def segments_free(self, starts: ArrayLike, ends: ArrayLike, clearance: float = 0.0) -> NDArray[np.bool_]: ...

    def segment_free(self, a: Sequence[float], b: Sequence[float], clearance: float = 0.0) -> bool: ...

    def pairs_free(self, points: ArrayLike, pairs: ArrayLike, clearance: float = 0.0) -> NDArray[np.bool_]: ...

    def check_query_point(self, value: Sequence[float], label: str = "point",
                          where: str | None = None) -> tuple[float, float]: ...
