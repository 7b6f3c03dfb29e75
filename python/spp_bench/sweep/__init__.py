"""Sweeps on Ray Tune: seeds x regimes x tasks, one trial per grid point.

    python -m spp_bench.sweep examples/sweeps/spp_lite.toml --out sweeps/spp-lite

or from Python::

    from spp_bench import sweep
    grid = sweep.load("examples/sweeps/spp_lite.toml")
    result = sweep.run_sweep(grid, "sweeps/spp-lite", max_concurrent=2)

Every trial writes the CLI's run folder under ``<sweep dir>/<run_id>/``, so
``spp-bench report`` and ``spp-bench submit`` take a sweep's runs unchanged. The grid format
is in :mod:`spp_bench.sweep.grid`, the Python-trainer protocol in :class:`Trial`.
"""

from spp_bench.sweep.grid import AXES, Grid, GridError, Point, expand, load
from spp_bench.sweep.runner import SweepResult, prepare, run_sweep
from spp_bench.sweep.state import SweepState
from spp_bench.sweep.summary import summary_markdown, summary_rows, write_summary
from spp_bench.sweep.trial import Trial

__all__ = [
    "AXES",
    "Grid",
    "GridError",
    "Point",
    "SweepResult",
    "SweepState",
    "Trial",
    "expand",
    "load",
    "prepare",
    "run_sweep",
    "summary_markdown",
    "summary_rows",
    "write_summary",
]
