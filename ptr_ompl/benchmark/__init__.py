"""The benchmark: RRT's first path on each map, then every post-processor on it (``ptr-ompl bench``).

* :mod:`.run`: :func:`run_benchmark` (the whole run, serial, ``--jobs`` or Dask) and the CLI options.
* :mod:`.trials`: one trial (plan, then every method on a copy of the raw path) and the methods' list.
* :mod:`.setups`: the checkers a trial runs on (``--checker``, ``--robot``, ``--planner``), counting calls.
* :mod:`.report`: per-map summaries, the text tables, CSV, the paper's tables and targets.
* :mod:`.markdown`, :mod:`.ompl_log`, :mod:`.figures`: ``--markdown``, ``--ompl-log`` and ``--figures``.

>>> from ptr_ompl.benchmark import run_benchmark, format_tables
"""

from .report import format_tables
from .run import add_arguments, run_benchmark, run_from_args, write_json

__all__ = ["run_benchmark", "format_tables", "write_json", "add_arguments", "run_from_args"]
