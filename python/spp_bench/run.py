"""``Run``: a run folder written from Python, in the CLI's format.

``spp-bench report`` and ``spp-bench submit`` accept it unchanged: ``train.jsonl`` holds the
phase records of the vector env (written by the same Rust code as the CLI's), ``eval.jsonl``
the checkpoint evaluations, ``run.json`` the settings, provenance and counters, with
``"driver": "python"``.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from types import TracebackType
from typing import Any

import gymnasium as gym
import numpy as np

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


class Run:
    """Trains in a loop you write, and records it as ``spp-bench run`` would.

    Checkpoints fall as in the CLI: at the first step at or past each multiple of
    ``eval_every`` env steps, and when ``train_steps`` is reached; each evaluates ``policy``
    on every split (``evaluate``'s protocol) and appends to ``eval.jsonl``.

    Example::

        envs = gym.make_vec("spp_bench/SPP-v2", num_envs=16, regime="ours-std")
        run = spp_bench.Run("runs", envs, agent_name="my-ppo", splits=["train", "pos-ood"],
                            eval_every=50_000, train_steps=500_000)
        obs, info = run.reset(seed=1)
        while not run.done:
            obs, reward, terminated, truncated, info = envs.step(act(obs))
            run.after_step(act)
        run.close()

    Args:
        out: the folder that holds run folders (``<out>/<run_id>/``).
        env: the vector env (fresh: a run starts at its first reset).
        agent_name: the agent's name in results and the leaderboard.
        splits: evaluation splits of the task.
        eval_every: checkpoint interval in env steps.
        train_steps: training env steps.
        run_id: folder name (default: task, splits, agent, regime, seed and a time stamp).
        episodes: episodes per split (default: each split's own number).
        greedy: recorded in the settings (a policy decides itself how it acts).
        agent_params: JSON-serialisable hyper-parameters, recorded in ``run.json``.
        privileged_agent: say ``True`` when the agent reads the oracle channel
            ``VectorEnv.privileged_states()``; results are then marked privileged. (The
            state-mode ``obs["state"]`` vector is part of the ``state`` track, as
            for the Rust PPO, and need no mark.)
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
        episodes: int | None = None,
        greedy: bool = False,
        agent_params: dict[str, Any] | None = None,
        privileged_agent: bool = False,
    ) -> None:
        if isinstance(splits, str):
            splits = [splits]
        if len(set(splits)) != len(splits):
            raise ValueError(f"splits {splits} name a split twice")
        self.env = _vector_env(env)
        self._args = dict(
            out=Path(out),
            run_id=run_id,
            agent_name=str(agent_name),
            agent_params_json=None if agent_params is None else json.dumps(agent_params),
            splits=list(splits),
            train_steps=int(train_steps),
            eval_every=int(eval_every),
            episodes=None if episodes is None else int(episodes),
            greedy=bool(greedy),
            privileged_agent=bool(privileged_agent),
        )
        self.train_steps = int(train_steps)
        self.path: Path | None = None
        self._policy: Policy | None = None
        self._call: Policy | None = None
        self.evaluations: list[dict[str, Any]] = []
        """Every evaluation record written so far."""

    def reset(self, seed: int | None = None) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """Resets the env (``env.reset(seed=seed)``: K initial resets) and creates the run
        folder. Call it once, before the first step."""
        if self.path is not None:
            raise RuntimeError(f"the run {self.path} has started; a run is reset only once")
        obs, info = self.env.reset(seed=seed if seed is not None else self.env.seed)
        self.path = Path(self.env._native.attach_run(command_line=list(sys.argv), **self._args))
        return obs, info

    @property
    def total_steps(self) -> int:
        """Env steps so far."""
        return self.env.total_steps

    @property
    def done(self) -> bool:
        """Whether training reached ``train_steps``."""
        return self.total_steps >= self.train_steps

    def after_step(self, policy: Policy) -> list[dict[str, Any]]:
        """Call after every ``env.step``: evaluates ``policy`` when a checkpoint is due.

        Returns:
            The evaluation records written now (one per split), or ``[]``.
        """
        if self.path is None:
            raise RuntimeError("call run.reset() before stepping")
        if self._policy is not policy:
            self._policy, self._call = policy, adapt(policy, self.env.single_action_space)
        records = [json.loads(r) for r in self.env._native.run_after_step(self._call)]
        self.evaluations.extend(records)
        return records

    def close(self) -> bool:
        """Writes the final ``run.json``; returns whether the run is complete."""
        if self.path is None:
            return False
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
