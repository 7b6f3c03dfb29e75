"""Runs a grid on Ray Tune: one function trial per grid point, run folders in the CLI's
format under the sweep directory, every checkpoint evaluation reported to Tune.

Each invocation (a new sweep or ``--resume``) is a fresh Tune experiment over every point of
the grid; trials are idempotent (``spp_bench.sweep.trial``), so complete runs are only read
back, stopped ones continue from their last checkpoint, and a sweep restored after a crash,
a killed worker or a lost node ends with the same run folders as an uninterrupted one.
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from spp_bench import __git_commit__, __version__
from spp_bench.sweep.grid import Grid, GridError, Point
from spp_bench.sweep.state import SWEEP_FILE, SweepState
from spp_bench.sweep.trial import check_point, run_point

Printer = Callable[[str], None]


def _trainable(config: dict[str, Any]) -> None:
    """The Ray Tune function trainable of one grid point."""
    import ray
    from ray import tune

    point = Point.from_json(config["point"])
    node = ray.get_runtime_context().get_node_id()

    def report(metrics: dict[str, Any]) -> None:
        tune.report({**metrics, "node_id": node})

    run_point(point, Path(config["out"]), Path(config["base"]), report, config["command_line"])


def _resources(config: dict[str, Any]) -> Any:
    from ray import tune

    return tune.PlacementGroupFactory([{"CPU": float(config["point"]["threads"])}])


def _fmt_result(result: dict[str, Any]) -> str:
    successes = "  ".join(
        f"{k.split('/', 1)[1]} {v:.3f}" for k, v in result.items() if k.startswith("success/")
    )
    return (
        f"checkpoint {result.get('checkpoint')}  steps {result.get('env_steps', 0):,}  "
        f"resets {result.get('resets', 0):,}  success {successes}"
    )


def _progress_callback(state: SweepState, printer: Printer) -> Any:
    from ray import tune

    total = len(state.data["trials"])

    class Progress(tune.Callback):
        """Keeps ``sweep.json`` current and prints one line per trial event."""

        def _rid(self, trial: Any) -> str:
            return str(trial.config["point"]["run_id"])

        def _done(self) -> int:
            return sum(t["state"] == "TERMINATED" for t in state.data["trials"].values())

        def on_trial_start(self, iteration: int, trials: list, trial: Any, **info: Any) -> None:
            rid = self._rid(trial)
            attempts = state.data["trials"][rid].get("attempts", 0) + 1
            state.update(rid, state="RUNNING", attempts=attempts, error=None)
            printer(f"[{self._done()}/{total}] {rid}: started (attempt {attempts})")

        def on_trial_result(
            self, iteration: int, trials: list, trial: Any, result: dict, **info: Any
        ) -> None:
            rid = self._rid(trial)
            last = {k: v for k, v in result.items() if k in ("checkpoint", "env_steps", "resets")}
            last.update({k: v for k, v in result.items() if k.startswith("success/")})
            state.update(rid, last=last, node_id=result.get("node_id"))
            printer(f"[{self._done()}/{total}] {rid}: {_fmt_result(result)}")

        def on_trial_complete(self, iteration: int, trials: list, trial: Any, **info: Any) -> None:
            rid = self._rid(trial)
            state.update(rid, state="TERMINATED")
            printer(f"[{self._done()}/{total}] {rid}: complete")

        def on_trial_recover(self, iteration: int, trials: list, trial: Any, **info: Any) -> None:
            rid = self._rid(trial)
            state.update(rid, state="RETRYING")
            printer(f"[{self._done()}/{total}] {rid}: failed; retrying from its last checkpoint")

        def on_trial_error(self, iteration: int, trials: list, trial: Any, **info: Any) -> None:
            rid = self._rid(trial)
            state.update(rid, state="ERROR")
            printer(f"[{self._done()}/{total}] {rid}: FAILED (the error follows at the end)")

    return Progress()


def _error_line(error: BaseException) -> str:
    """The last line of a trial's error (Ray wraps the trial's own exception)."""
    cause = getattr(error, "cause", None) or error.__cause__ or error
    lines = [line for line in str(cause).strip().splitlines() if line.strip()]
    return f"{type(cause).__name__}: {lines[-1] if lines else cause!r}"


def _record_errors(results: Any, state: SweepState, say: Printer) -> None:
    """Writes each failed trial's error into ``sweep.json`` and prints it."""
    for result in results:
        if result.error is None:
            continue
        rid = str(result.config["point"]["run_id"])
        message = _error_line(result.error)
        state.update(rid, state="ERROR", error=message)
        say(f"{rid}: {message}")


@dataclass
class SweepResult:
    """What a finished invocation of a sweep left."""

    root: Path
    """The sweep directory."""
    trials: dict[str, dict[str, Any]]
    """``sweep.json``'s trial entries by run id (``state``: TERMINATED, ERROR, ...)."""
    wall_s: float
    """Seconds this invocation took."""

    @property
    def ok(self) -> bool:
        """Whether every trial completed."""
        return all(t["state"] == "TERMINATED" for t in self.trials.values())


def prepare(grid: Grid, out: Path, resume: bool) -> SweepState:
    """Checks every grid point (before Ray starts anything) and creates or re-opens the sweep
    directory.

    Raises:
        GridError: a grid point that cannot run (named), ``out`` holding another grid's
            sweep, or ``out`` a file or a folder of other files (a sweep adopts only its own).
    """
    for point in grid.points:
        check_point(point, grid.base, out)
    if (out / SWEEP_FILE).exists():
        state = SweepState.load(out)
        state.check_same_grid(grid)
        return state
    if resume:
        raise GridError(f"{out}: not a sweep directory (no {SWEEP_FILE}); nothing to resume")
    if out.exists() and not out.is_dir():
        raise GridError(f"{out} is a file; a sweep writes a folder: give another --out")
    if out.is_dir() and any(out.iterdir()):
        names = sorted(e.name for e in out.iterdir())
        shown = ", ".join(names[:5]) + (f" and {len(names) - 5} more" if len(names) > 5 else "")
        raise GridError(
            f"{out} holds files that are not a sweep's ({shown}; no {SWEEP_FILE}); nothing was "
            "changed: give an empty or new folder as --out"
        )
    versions = {"spp_bench": __version__, "git_commit": __git_commit__, "ray": _ray_version()}
    return SweepState.create(out, grid, versions)


def _ray_version() -> str:
    import ray

    return str(ray.__version__)


def run_sweep(
    grid: Grid,
    out: str | Path,
    *,
    address: str | None = None,
    max_concurrent: int | None = None,
    max_failures: int = 2,
    resume: bool = False,
    num_cpus: int | None = None,
    printer: Printer | None = print,
    command_line: list[str] | None = None,
) -> SweepResult:
    """Runs every point of ``grid`` as a Ray Tune trial; returns when all have ended.

    Args:
        grid: the grid (``spp_bench.sweep.load`` or ``expand``).
        out: the sweep directory: ``sweep.json``, one run folder per point (``<run_id>/``) and
            Ray's experiment state (``ray/``). On a cluster it must be shared storage.
        address: a Ray cluster to join (``"auto"``, ``"ray://host:10001"``); ``None`` starts
            a local Ray (or uses the one this process already started).
        max_concurrent: at most this many trials at once (default: as many as the CPUs fit).
        max_failures: Tune retries a failed trial (killed worker, lost node) this often;
            each retry continues from the run's last checkpoint.
        resume: continue the sweep in ``out`` (its ``sweep.json`` must hold this grid).
        num_cpus: CPUs of a local Ray (default: all).
        printer: receives the progress lines (``None``: silent).
        command_line: recorded in each run's ``run.json`` (default: ``sys.argv``).

    Raises:
        GridError: before any trial starts, for a grid point that cannot run or an ``out``
            that holds another grid's sweep.
    """
    # Tune's own progress table is replaced by the lines of `printer` (verbose=0 silences
    # the legacy reporter; the new one would still print its banner).
    os.environ.setdefault("RAY_AIR_NEW_OUTPUT", "0")
    import ray
    from ray import tune

    out = Path(out).resolve()
    say = printer or (lambda _line: None)
    state = prepare(grid, out, resume)
    started_ray = False
    if not ray.is_initialized():
        kwargs: dict[str, Any] = {"include_dashboard": False, "logging_level": "ERROR"}
        if address is None:
            kwargs["num_cpus"] = num_cpus
        else:
            kwargs["address"] = address
        ray.init(**kwargs)
        started_ray = True
    points = state.points()
    config = {
        "point": tune.grid_search([p.to_json() for p in points]),
        "out": str(out),
        "base": str(grid.base),
        "command_line": list(command_line if command_line is not None else sys.argv),
    }
    attempt = 1 + sum(1 for p in (out / "ray").glob("attempt-*")) if (out / "ray").exists() else 1

    def trial_name(trial: Any) -> str:
        return str(trial.config["point"]["run_id"])

    start = time.monotonic()
    say(f"sweep {grid.name!r}: {len(points)} trials in {out} (Ray {ray.__version__})")
    try:
        tuner = tune.Tuner(
            tune.with_resources(_trainable, _resources),
            param_space=config,
            tune_config=tune.TuneConfig(
                max_concurrent_trials=max_concurrent,
                trial_name_creator=trial_name,
                trial_dirname_creator=trial_name,
            ),
            run_config=tune.RunConfig(
                name=f"attempt-{attempt}",
                storage_path=str(out / "ray"),
                verbose=0,
                failure_config=tune.FailureConfig(max_failures=max_failures),
                callbacks=[_progress_callback(state, say)],
            ),
        )
        _record_errors(tuner.fit(), state, say)
    finally:
        if started_ray:
            ray.shutdown()
    return SweepResult(root=out, trials=state.data["trials"], wall_s=time.monotonic() - start)
