"""A Python-driven line-world run that continues itself (``resume="auto"``): the subject of the
resume and crash tests. Run as a script, it drives ``out/run_id`` to its end::

    python driver.py OUT RUN_ID AGENT [TRAIN_STEPS]   # AGENT: rust-random or numpy
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

import spp_bench

SEED = 5
NUM_ENVS = 4
TRAIN_STEPS = 40_000
EVAL_EVERY = 2_000
EPISODES = 4
SPLITS = ["train", "far"]


class NumpyAgent:
    """A deterministic agent with state that matters: action preferences learned from the
    rewards, and its own seeded exploration stream. ``save``/``load`` keep both."""

    def __init__(self, seed: int, n_actions: int) -> None:
        self.rng = np.random.default_rng(seed)
        self.prefs = np.zeros(n_actions)
        self.updates = 0
        self._last: np.ndarray | None = None

    def act(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        k = obs["proprio"].shape[0]
        explore = self.rng.random(k) < 0.3
        greedy = np.full(k, int(np.argmax(self.prefs)))
        self._last = np.where(explore, self.rng.integers(0, len(self.prefs), k), greedy)
        return self._last

    def learn(self, rewards: np.ndarray) -> None:
        assert self._last is not None
        np.add.at(self.prefs, self._last, 0.05 * (rewards - self.prefs[self._last]))
        self.updates += 1

    def policy(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        k = obs["proprio"].shape[0]
        return np.full(k, int(np.argmax(self.prefs)))

    def save(self, folder: str) -> None:
        state = {
            "rng": self.rng.bit_generator.state,
            "prefs": self.prefs.tolist(),
            "updates": self.updates,
            "last": None if self._last is None else self._last.tolist(),
        }
        (Path(folder) / "numpy_agent.json").write_text(json.dumps(state))

    def load(self, folder: str) -> None:
        state = json.loads((Path(folder) / "numpy_agent.json").read_text())
        self.rng.bit_generator.state = state["rng"]
        self.prefs = np.array(state["prefs"])
        self.updates = int(state["updates"])
        self._last = None if state["last"] is None else np.array(state["last"])


def make_envs() -> spp_bench.VectorEnv:
    """The driver's vector env (line world, ``ours-std``, K envs, its seed)."""
    return spp_bench.VectorEnv("line", NUM_ENVS, regime="ours-std", seed=SEED)


def make_run(
    out: Path, envs: Any, agent: str, *, train_steps: int = TRAIN_STEPS, **run_kwargs: Any
) -> spp_bench.Run:
    """The driver's ``Run`` of ``envs`` (its splits, interval and episodes)."""
    return spp_bench.Run(
        out, envs, agent, SPLITS, EVAL_EVERY, train_steps, episodes=EPISODES, **run_kwargs
    )


def drive(
    out: Path,
    run_id: str,
    agent: str,
    *,
    resume: Any = "auto",
    train_steps: int = TRAIN_STEPS,
    stop_at: int | None = None,
    **run_kwargs: Any,
) -> Path:
    """Trains ``out/run_id`` to its end (continuing what is there); returns the folder. With
    ``stop_at``, stops at that many env steps and drops the run unclosed (a crash)."""
    envs = make_envs()
    numpy_agent = NumpyAgent(SEED, int(envs.single_action_space.n))
    io: dict[str, Any] = {}
    if agent == "numpy":
        io = {"save": numpy_agent.save, "load": numpy_agent.load}
    run = make_run(
        out, envs, agent, train_steps=train_steps, run_id=run_id, resume=resume, **io, **run_kwargs
    )
    end = train_steps if stop_at is None else stop_at
    try:
        obs, _ = run.reset(seed=SEED)
        while run.total_steps < end:
            if agent == "numpy":
                obs, reward, *_ = envs.step(numpy_agent.act(obs))
                numpy_agent.learn(reward)
                run.after_step(numpy_agent.policy)
            else:
                envs.step(envs.sample_agent_actions())
                run.after_step("random")
        if stop_at is None:
            assert run.close()
    finally:
        envs.close()  # releases the run folder's lock, also when interrupted
    assert run.path is not None
    return run.path


if __name__ == "__main__":
    steps = int(sys.argv[4]) if len(sys.argv) > 4 else TRAIN_STEPS
    drive(Path(sys.argv[1]), sys.argv[2], sys.argv[3], train_steps=steps)
