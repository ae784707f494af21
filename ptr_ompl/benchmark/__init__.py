"""The benchmark: RRT's first path on each map, then every post-processor on it (``ptr-ompl bench``).

* :mod:`.run`: :func:`run_benchmark` (the whole run, serial, ``--jobs`` or Dask), the CLI options, ``--json``.
* :mod:`.options`: :class:`~.options.BenchOptions`, every option of a run, checked once.
* :mod:`.records`: :class:`~.records.TrialRecord`, the schema of a trial's record that every writer reads.
* :mod:`.trials`: one trial (plan, then every method on a copy of the raw path).
* :mod:`.methods`: the methods a trial can run, how each kind is run, its seed and its budget.
* :mod:`.setups`: the checkers a trial runs on (``--checker``, ``--robot``, ``--planner``), counting calls.
* :mod:`.report`: per-map summaries, the text tables, CSV, the paper's tables and targets.
* :mod:`.markdown`, :mod:`.ompl_log`, :mod:`.figures`: ``--markdown``, ``--ompl-log`` and ``--figures``.

>>> from ptr_ompl.benchmark import BenchOptions, run_benchmark, format_tables
"""

from .options import BenchOptions
from .records import TrialRecord
from .report import format_tables
from .run import add_arguments, read_json, run_benchmark, run_from_args, write_json

__all__ = ["run_benchmark", "BenchOptions", "TrialRecord", "format_tables", "write_json", "read_json", "add_arguments",
           "run_from_args"]
