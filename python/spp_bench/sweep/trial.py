"""One sweep trial: one grid point trained to its end in its run folder.

A Rust agent runs the Rust trainer in-process (``spp-bench run``'s code, the GIL released).
A Python trainer (``agent = "python:module:function"``) gets a :class:`Trial` and trains in a
loop of its own through ``trial.make_envs()`` and ``trial.make_run()``.

A trial is idempotent, which is what makes a sweep restorable: a complete run folder is
reported and kept, an incomplete Rust-agent run resumes from its last checkpoint (the harness
resumes bit-identically, so no record is lost or duplicated), and so does an incomplete
Python-trainer run whose trainer gives ``trial.make_run`` its agent's ``save`` and ``load``
(the run's checkpoints then hold the agent's state); one that does not starts again from step 0
(a deterministic trainer gives the same records).
"""

from __future__ import annotations

import importlib
import importlib.util
import itertools
import json
import os
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from spp_bench import _native
from spp_bench._folders import remove_run_folder
from spp_bench.run import Run
from spp_bench.sweep.grid import PYTHON_AGENT, GridError, Point
from spp_bench.vector import VectorEnv

Reporter = Callable[[dict[str, Any]], None]
"""Receives one dict per checkpoint: ``checkpoint``, ``env_steps``, ``resets``,
``success/<split>`` for every split, ``run_id``."""


def load_trainer(agent: str, base: Path) -> Callable[[Trial], None]:
    """The Python trainer named ``python:<module or file.py>:<function>`` (a file path is
    relative to ``base``, the grid file's folder).

    Raises:
        GridError: the module or the function cannot be loaded.
    """
    target = agent[len(PYTHON_AGENT) :]
    module_name, sep, func = target.rpartition(":")
    if not sep or not module_name or not func:
        raise GridError(
            f"agent {agent!r}: a Python trainer is python:<module or file.py>:<function>"
        )
    try:
        if module_name.endswith(".py"):
            path = Path(module_name)
            path = path if path.is_absolute() else base / path
            spec = importlib.util.spec_from_file_location(f"_spp_trainer_{path.stem}", path)
            if spec is None or spec.loader is None or not path.is_file():
                raise GridError(f"agent {agent!r}: no such file {path}")
            module = importlib.util.module_from_spec(spec)
            sys.modules[spec.name] = module
            spec.loader.exec_module(module)
        else:
            module = importlib.import_module(module_name)
    except GridError:
        raise
    except Exception as e:  # an import error of the user's module, reported as such
        raise GridError(f"agent {agent!r}: cannot import {module_name}: {e!r}") from e
    fn = getattr(module, func, None)
    if not callable(fn):
        raise GridError(f"agent {agent!r}: {module_name} has no function {func!r}")
    return fn


def checkpoint_metrics(records: list[dict[str, Any]], run_id: str) -> dict[str, Any]:
    """One checkpoint's evaluation records (one per split) as one Tune result."""
    first = records[0]
    metrics: dict[str, Any] = {
        "run_id": run_id,
        "checkpoint": first["checkpoint"],
        "env_steps": first["total_steps"],
        "resets": first["total_resets"],
    }
    for r in records:
        metrics[f"success/{r['split']}"] = r["success_rate"]
    return metrics


def group_by_checkpoint(records: list[dict[str, Any]]) -> list[list[dict[str, Any]]]:
    """Evaluation records (in file order) grouped by checkpoint: a checkpoint has one record
    per split it evaluated (with ``split_eval_every``, some checkpoints evaluate fewer)."""
    return [list(g) for _, g in itertools.groupby(records, key=lambda r: r["checkpoint"])]


class CheckpointGrouper:
    """Collects evaluation records and passes each complete checkpoint to ``report``: when it
    has one record per split, or (a checkpoint that left out splits with their own interval)
    when the next checkpoint's first record arrives or :meth:`flush` is called."""

    def __init__(self, splits: int, run_id: str, report: Reporter) -> None:
        self.splits, self.run_id, self.report = splits, run_id, report
        self.pending: list[dict[str, Any]] = []

    def __call__(self, record: dict[str, Any]) -> None:
        if self.pending and self.pending[0]["checkpoint"] != record["checkpoint"]:
            self.flush()
        self.pending.append(record)
        if len(self.pending) == self.splits:
            self.flush()

    def flush(self) -> None:
        """Reports the checkpoint collected so far, if any."""
        if self.pending:
            records, self.pending = self.pending, []
            self.report(checkpoint_metrics(records, self.run_id))


@dataclass
class Trial:
    """What a Python trainer gets: the grid point's settings and where to write.

    A trainer is ``def train(trial: Trial) -> None``: it builds its envs with
    :meth:`make_envs`, its run with :meth:`make_run`, trains until ``run.done`` (calling
    ``run.after_step(policy)`` after every step) and returns; the sweep closes the run.
    ``python/examples/ppo_torch.py`` has one (``train``).
    """

    point: Point
    out: Path
    report: Reporter | None = None
    _run: Run | None = None

    @property
    def run(self) -> Run | None:
        """The run :meth:`make_run` made (``None`` before)."""
        return self._run

    @property
    def seed(self) -> int:
        """The run seed (seed your own RNGs, e.g. ``torch.manual_seed``, from it)."""
        return self.point.seed

    @property
    def agent_options(self) -> dict[str, str]:
        """The grid's ``agent_options`` (strings, as on the command line)."""
        return dict(self.point.agent_options)

    def make_envs(self, **kwargs: Any) -> VectorEnv:
        """The training vector env of this point (task, regime, seed, K, obs mode, task
        options, threads); ``kwargs`` add VectorEnv settings such as ``autoreset_mode``."""
        p = self.point
        return VectorEnv(
            p.task,
            p.envs,
            regime=p.regime,
            obs_mode=p.obs_mode,
            seed=p.seed,
            options=dict(p.options),
            threads=p.threads,
            **kwargs,
        )

    def make_run(
        self,
        envs: VectorEnv,
        agent_name: str,
        *,
        agent_params: dict[str, Any] | None = None,
        privileged_agent: bool = False,
        save: Callable[[str], Any] | None = None,
        load: Callable[[str], Any] | None = None,
    ) -> Run:
        """The run folder of this point for ``envs`` (train steps and checkpoint interval from
        the grid, else the task's lite protocol); its evaluations are reported to the sweep.

        With the agent's ``save`` and ``load`` (see :class:`spp_bench.Run`), a trial killed
        mid-run continues from its newest checkpoint when the sweep resumes; without them it
        starts over."""
        p = self.point
        root = self.out / p.run_id
        resumable = save is not None and load is not None
        if not resumable and root.exists():  # this trial's own unfinished run: start over
            remove_run_folder(root)
        spec = json.loads(envs._native.spec_json())["defaults"]
        train_steps = p.train_steps if p.train_steps is not None else spec["lite_train_steps"]
        eval_every = p.eval_every if p.eval_every is not None else spec["lite_eval_every"]
        run = _ReportingRun(
            self.out,
            envs,
            agent_name,
            list(p.splits),
            min(eval_every, max(train_steps, 1)),
            train_steps,
            run_id=p.run_id,
            split_eval_every=dict(p.split_eval_every),
            episodes=p.episodes,
            greedy=p.greedy,
            agent_params=agent_params,
            privileged_agent=privileged_agent,
            save=save,
            load=load,
            resume="auto" if resumable else False,
        )
        run.grouper = CheckpointGrouper(len(p.splits), p.run_id, self.report or (lambda m: None))
        self._run = run
        return run


class _ReportingRun(Run):
    grouper: CheckpointGrouper

    def after_step(self, policy: Any) -> list[dict[str, Any]]:
        records = super().after_step(policy)
        for r in records:
            self.grouper(r)
        self.grouper.flush()  # after_step returns a whole checkpoint
        return records


def run_status(root: Path) -> str | None:
    """The ``status`` of the run folder ``root`` (``None`` when it has no ``run.json``)."""
    path = root / "run.json"
    if not path.exists():
        return None
    return str(json.loads(path.read_text())["status"])


def read_evals(root: Path) -> list[dict[str, Any]]:
    """The evaluation records of the run folder ``root`` (``[]`` when it has none)."""
    path = root / "eval.jsonl"
    if not path.exists():
        return []
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def completed_metrics(root: Path, point: Point) -> list[dict[str, Any]]:
    """The checkpoint results of a finished run folder, from its ``eval.jsonl``."""
    return [checkpoint_metrics(g, point.run_id) for g in group_by_checkpoint(read_evals(root))]


def run_point(
    point: Point,
    out: Path,
    base: Path,
    report: Reporter,
    command_line: list[str],
) -> str:
    """Trains ``point`` to its end in ``out/<run_id>`` (resuming what is there); returns what
    was done: ``complete`` (already), ``new``, ``resumed`` or ``restarted``."""
    root = out / point.run_id
    status = run_status(root)
    if status == "complete":
        for metrics in completed_metrics(root, point):
            report(metrics)
        return "complete"
    if point.python_agent:
        if status is None and root.exists():  # nothing to resume without its run.json
            remove_run_folder(root)
        trainer = load_trainer(point.agent, base)
        trial = Trial(point=point, out=out, report=report)
        try:
            trainer(trial)
        except BaseException:
            if trial.run is not None:  # release the run folder for the retry
                trial.run.env.close()
            raise
        if trial.run is None:
            raise RuntimeError(f"trainer {point.agent} returned without calling trial.make_run")
        if not trial.run.close():
            raise RuntimeError(
                f"trainer {point.agent} returned before training reached its steps ({root})"
            )
        if status is None:
            return "new"
        return "restarted" if trial.run.resumed_at_step is None else "resumed"
    grouper = CheckpointGrouper(len(point.splits), point.run_id, report)
    # The Rust learner (candle) keeps its own thread pools, every physical core unless told: give
    # them the trial's threads, as `spp-bench run` does (its results do not depend on the count).
    for name in ("RAYON_NUM_THREADS", "CANDLE_NUM_THREADS"):
        os.environ.setdefault(name, str(point.threads))

    def on_eval(line: str) -> None:
        grouper(json.loads(line))

    if status is None:
        if root.exists():  # a folder a killed trial left before its first run.json
            remove_run_folder(root)
        try:
            _native.train_run(
                json.dumps(point.plan(out)),
                threads=point.threads,
                command_line=command_line,
                interrupt_at_step=point.interrupt_at_step,
                on_eval=on_eval,
            )
        finally:  # a checkpoint that left out splits is reported even if training stops
            grouper.flush()
        return "new"
    try:
        _native.train_run(
            resume=str(root), threads=point.threads, command_line=command_line, on_eval=on_eval
        )
    finally:
        grouper.flush()
    return "resumed"


def check_point(point: Point, base: Path, out: Path) -> None:
    """Refuses a grid point that cannot run, before any trial starts.

    Raises:
        GridError: naming the point and what is wrong (unknown task, split, agent, regime,
            option; a Python trainer that does not import).
    """
    try:
        _native.check_run(json.dumps(point.plan(out)))
        if point.python_agent:
            load_trainer(point.agent, base)
    except (ValueError, GridError) as e:
        raise GridError(f"grid point {point.label()}: {e}") from e
