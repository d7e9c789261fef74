"""Studies of many simulations: a deterministic parallel map and the TOML sweep runner.

One concept per module:

- :mod:`.engine`: :func:`run_many`, ``[func(t) for t in tasks]`` in task order on one process,
  a local process pool or Dask distributed;
- :mod:`.studies`: what one row runs (the registry of sweepable studies, starting with ``step``);
- :mod:`.spec`: the sweep file (TOML) and its validation, and the seeded rows it describes;
- :mod:`.store`: the journal that makes a sweep resumable, and the results file (CSV/Parquet);
- :mod:`.runner`: :func:`run_sweep`, the four together (``seasim sweep SPEC``).
"""

from .engine import LOCAL, default_workers, run_many
from .runner import SweepResult, result_columns, run_sweep
from .spec import DISTRIBUTIONS, Distribution, SweepSpec, load_spec, parse_spec
from .store import RowStore, journal_path, write_results
from .studies import STUDIES, Option, Study, get_study, run_row

__all__ = [
    "run_many",
    "default_workers",
    "LOCAL",
    "run_sweep",
    "SweepResult",
    "result_columns",
    "SweepSpec",
    "Distribution",
    "DISTRIBUTIONS",
    "load_spec",
    "parse_spec",
    "RowStore",
    "journal_path",
    "write_results",
    "STUDIES",
    "Study",
    "Option",
    "get_study",
    "run_row",
]
