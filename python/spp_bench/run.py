"""``Run``: a run folder written from Python, in the CLI's format, that survives a crash.

``spp-bench report`` and ``spp-bench submit`` accept it unchanged: ``train.jsonl`` holds the
phase records of the vector env (written by the same Rust code as the CLI's), ``eval.jsonl``
the checkpoint evaluations, ``run.json`` the settings, provenance and counters, with
``"driver": "python"``, and ``ckpt-<steps>/`` the checkpoints: the harness's state (as the
CLI's) and the agent's part, written by the agent's ``save``. A run stopped at any moment
(``kill -9``, a preempted job, Ctrl-C) continues from its newest checkpoint with
``resume=True`` (or ``"auto"``) and writes the same ``train.jsonl`` / ``eval.jsonl``, byte for
byte, as a run that was never stopped, given a deterministic agent.
"""

from __future__ import annotations

import json
import sys
import warnings
from collections.abc import Callable, Mapping
from pathlib import Path
from types import TracebackType
from typing import Any, Literal

import gymnasium as gym
import numpy as np

from spp_bench import _native
from spp_bench._folders import live_lock_holder
from spp_bench._policy import Policy, adapt
from spp_bench.vector import VectorEnv


def _vector_env(env: Any) -> VectorEnv:
    inner = env.unwrapped if hasattr(env, "unwrapped") else env
    if isinstance(inner, VectorEnv):
        return inner
    if isinstance(inner, gym.Env) and hasattr(inner, "vector_env"):
        return inner.vector_env
    raise TypeError(
        f"Run needs an spp_bench vector env (gym.make_vec('spp_bench/...')), got {type(env)}"
    )


# What a start that never wrote ``run.json`` leaves (a kill in its first milliseconds).
_TORN_START = {".lock", "train.jsonl", "eval.jsonl"}

AgentIO = Callable[[str], Any]
"""``save(dir)`` / ``load(dir)``: write or read the agent's part of a checkpoint in ``dir``."""


def _torn_start(root: Path) -> bool:
    """Whether ``root`` holds only what a start killed before its ``run.json`` leaves (and no
    live process holds its lock)."""
    if not root.is_dir() or live_lock_holder(root) is not None:
        return False
    entries = list(root.iterdir())
    return all(
        e.name in _TORN_START and (e.name == ".lock" or e.stat().st_size == 0) for e in entries
    )


def _is_complete(root: Path) -> bool:
    """Whether the run folder ``root`` holds a complete run (its ``run.json`` says so)."""
    try:
        return json.loads((root / "run.json").read_text()).get("status") == "complete"
    except (OSError, ValueError):
        return False  # the resume reports what is wrong with it


class Run:
    """Trains in a loop you write, and records it as ``spp-bench run`` would.

    Checkpoints fall as in the CLI: at the first step at or past each multiple of
    ``eval_every`` env steps, and when ``train_steps`` is reached; each evaluates ``policy``
    on every split (``evaluate``'s protocol; a split in ``split_eval_every`` only on its own
    interval and at the end), appends to ``eval.jsonl`` and writes
    ``ckpt-<steps>/`` (the harness's state and, with ``save``, the agent's).

    Example (a run that continues where a killed one stopped)::

        envs = gym.make_vec("spp_bench/SPP-v2", num_envs=16, regime="ours-std")
        run = spp_bench.Run("runs", envs, agent_name="my-ppo", splits=["train", "pos-ood"],
                            eval_every=50_000, train_steps=500_000, run_id="my-ppo-s1",
                            save=agent.save, load=agent.load, resume="auto")
        obs, info = run.reset(seed=1)
        while not run.done:
            obs, reward, terminated, truncated, info = envs.step(agent.act(obs))
            run.after_step(agent.act)
        run.close()

    Args:
        out: the folder that holds run folders (``<out>/<run_id>/``).
        env: the vector env (fresh: a run starts at its first reset).
        agent_name: the agent's name in results and the leaderboard.
        splits: evaluation splits of the task.
        eval_every: checkpoint interval in env steps.
        split_eval_every: splits evaluated on a longer interval of their own, e.g.
            ``{"vis-ood": 500_000}``: each a multiple of ``eval_every``; such a split is
            evaluated only at the checkpoints on its interval and at the last (dense curves
            on some splits, the others for less). Recorded in ``run.json``.
        train_steps: training env steps.
        run_id: folder name (default: task, splits, agent, regime, seed and a UTC time stamp,
            as the CLI's; give one to resume).
        episodes: episodes per split (default: each split's own number).
        greedy: recorded in the settings (a policy decides itself how it acts).
        agent_params: JSON-serialisable hyper-parameters, recorded in ``run.json``.
        privileged_agent: say ``True`` when the agent reads the oracle channel
            ``VectorEnv.privileged_states()``; results are then marked privileged. (The
            state-mode ``obs["state"]`` vector is part of the ``state`` track, as
            for the Rust PPO, and need no mark.)
        save: ``save(dir)`` writes everything the agent needs to continue (weights, optimiser,
            buffers, RNG states) into the checkpoint's ``agent/`` folder; it is sealed with the
            harness's part. Raising leaves the previous checkpoint intact.
            :func:`spp_bench.checkpoint.torch_io` makes one for PyTorch modules.
        load: ``load(dir)`` restores what ``save`` wrote (called on resume).
        resume: ``False``: a new run (an existing folder is refused); ``True``: continue
            ``<out>/<run_id>`` from its newest undamaged checkpoint (from the start when it
            has none; a complete run is refused); ``"auto"``: continue it if it exists, else
            start it, and when it is already complete (a kill after the last checkpoint, a
            sweep's retry) hand it back finished: ``run.done`` is true at once, ``after_step``
            and ``close`` write nothing, its records are untouched, ``run.evaluations`` holds
            them and a ``UserWarning`` says so. A resume with other settings (agent, task,
            regime, seed, K, obs mode, options, splits, steps) is refused naming each field.
        keep_checkpoints: keep only the newest N checkpoints (default: all; a resumed run
            keeps what it started with unless given).
        allow_commit_change: resume a run last written by another build of spp-bench (its
            records may then mix two versions; the commits are recorded in ``run.json``).
    """

    def __init__(
        self,
        out: str | Path,
        env: Any,
        agent_name: str,
        splits: list[str],
        eval_every: int,
        train_steps: int,
        *,
        run_id: str | None = None,
        split_eval_every: Mapping[str, int] | None = None,
        episodes: int | None = None,
        greedy: bool = False,
        agent_params: dict[str, Any] | None = None,
        privileged_agent: bool = False,
        save: AgentIO | None = None,
        load: AgentIO | None = None,
        resume: bool | Literal["auto"] = False,
        keep_checkpoints: int | None = None,
        allow_commit_change: bool = False,
    ) -> None:
        if isinstance(splits, str):
            splits = [splits]
        _native.check_splits(list(splits))
        if resume not in (False, True, "auto"):
            raise ValueError(f"resume {resume!r}; accepted: False, True, 'auto'")
        if resume and run_id is None:
            raise ValueError("resume needs the run_id of the run to continue")
        for name, fn in (("save", save), ("load", load)):
            if fn is not None and not callable(fn):
                raise TypeError(f"{name} must be a callable taking a folder path, got {fn!r}")
        self.env = _vector_env(env)
        self._request: dict[str, Any] = dict(
            out=str(Path(out)),
            run_id=run_id,
            agent_name=str(agent_name),
            agent_params=agent_params,
            splits=list(splits),
            train_steps=int(train_steps),
            eval_every=int(eval_every),
            split_eval_every={str(k): int(v) for k, v in (split_eval_every or {}).items()},
            episodes=None if episodes is None else int(episodes),
            greedy=bool(greedy),
            privileged_agent=bool(privileged_agent),
            command_line=list(sys.argv),
            keep_checkpoints=None if keep_checkpoints is None else int(keep_checkpoints),
            allow_commit_change=bool(allow_commit_change),
        )
        self._out = Path(out)
        self._save = save
        self._load = load
        self._resume = resume
        self.train_steps = int(train_steps)
        self.path: Path | None = None
        self.resumed_at_step: int | None = None
        """Env steps the run continued from (``None``: a new run; 0: resumed with no
        checkpoint yet, so from the start)."""
        self.complete_before = False
        """Whether ``resume="auto"`` found the run already complete (nothing is trained or
        written; ``done`` is true)."""
        self._policy: Policy | None = None
        self._call: Policy | None = None
        self.evaluations: list[dict[str, Any]] = []
        """Every evaluation record of the run (on resume: those its folder kept, then the
        new ones)."""

    def _folder_to_resume(self) -> Path | None:
        run_id = self._request["run_id"]
        if not self._resume or run_id is None:
            return None
        root = self._out / run_id
        if (root / "run.json").exists():
            return root
        if self._resume == "auto":
            if root.exists() and _torn_start(root):
                for entry in root.iterdir():
                    entry.unlink()
            return None
        raise FileNotFoundError(f"cannot resume {root}: it holds no run.json")

    def reset(self, seed: int | None = None) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """Starts the run: resets the env (``env.reset(seed=seed)``: K initial resets) and
        creates the run folder; or, resuming, rebuilds the envs with the run's seed and
        restores its newest checkpoint (the agent's part through ``load``). Call it once,
        before the first step.

        Returns:
            ``(obs, info)``. A resumed run returns the observations at its checkpoint, and
            ``info`` holds ``prompt`` and ``resumed_at_step``.
        """
        if self.path is not None:
            raise RuntimeError(f"the run {self.path} has started; a run is reset only once")
        request = json.dumps(self._request)
        root = self._folder_to_resume()
        if root is not None and self._resume == "auto" and _is_complete(root):
            return self._adopt_complete(root, request, seed)
        if root is None:
            obs, info = self.env.reset(seed=seed if seed is not None else self.env.seed)
            path = self.env._native.attach_run(request, self._save)
            self.path = Path(path)
            return obs, info
        path, obs, prompts, at_step, checkpoint, skipped, run_seed = self.env._native.resume_run(
            str(root), request, seed, self._save, self._load
        )
        for why in skipped:
            warnings.warn(f"passing over a damaged checkpoint: {why}", stacklevel=2)
        self.env._adopt_run(obs, int(run_seed))
        self.path = Path(path)
        self.resumed_at_step = int(at_step)
        evals = self.path / "eval.jsonl"
        if evals.exists():
            lines = evals.read_text().splitlines()
            self.evaluations = [json.loads(line) for line in lines if line.strip()]
        everyone = np.ones(self.env.num_envs, dtype=bool)
        info = {
            "prompt": np.array(prompts, dtype=object),
            "_prompt": everyone,
            "resumed_at_step": int(at_step),
            "checkpoint": checkpoint,
        }
        return obs, info

    def _adopt_complete(
        self, root: Path, request: str, seed: int | None
    ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """``resume="auto"`` on a complete run: checks its settings, resets the env with its
        seed (no run attached: nothing is written) and hands the run back finished."""
        run_seed = self.env._native.check_complete_run(str(root), request, seed)
        obs, info = self.env.reset(seed=int(run_seed))
        self.path = root
        self.complete_before = True
        self.resumed_at_step = self.train_steps  # checked equal to the run's
        evals = root / "eval.jsonl"
        if evals.exists():
            lines = evals.read_text().splitlines()
            self.evaluations = [json.loads(line) for line in lines if line.strip()]
        warnings.warn(
            f"{root} is a complete run ({self.resumed_at_step:,} steps); resume='auto' hands "
            "it back finished: nothing is trained and its records are left as they are",
            stacklevel=3,
        )
        return obs, {**info, "resumed_at_step": self.resumed_at_step, "complete": True}

    @property
    def total_steps(self) -> int:
        """Env steps so far (a run handed back complete: its ``train_steps``)."""
        if self.complete_before:
            return self.train_steps
        return self.env.total_steps

    @property
    def done(self) -> bool:
        """Whether training reached ``train_steps``."""
        return self.total_steps >= self.train_steps

    def after_step(self, policy: Policy) -> list[dict[str, Any]]:
        """Call after every ``env.step``: when a checkpoint is due, evaluates ``policy`` and
        writes the checkpoint (calling ``save``).

        Returns:
            The evaluation records written now (one per split), or ``[]``.
        """
        if self.path is None:
            raise RuntimeError("call run.reset() before stepping")
        if self.complete_before:
            return []
        if self._policy is not policy:
            self._policy, self._call = policy, adapt(policy, self.env.single_action_space)
        records = [json.loads(r) for r in self.env._native.run_after_step(self._call)]
        self.evaluations.extend(records)
        return records

    def close(self) -> bool:
        """Writes the final ``run.json``; returns whether the run is complete."""
        if self.path is None:
            return False
        if self.complete_before:
            return True
        return bool(self.env._native.finish_run())

    def __enter__(self) -> Run:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
