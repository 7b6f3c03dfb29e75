"""Stable-Baselines3 PPO on spp_bench through ``spp_bench.sb3.wrap``, writing a run folder.

    pip install './python[sb3]'
    python python/examples/sb3_ppo.py --regime ours-std --train-steps 200000 --out runs

SB3 needs ``SAME_STEP`` autoreset (``terminal_observation`` in its infos). The harness
still decides and counts resets; evaluations at each checkpoint use SB3's ``predict`` on
the official seeded tasks and are written to the run folder.
"""

from __future__ import annotations

import argparse

import numpy as np
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback

import spp_bench
import spp_bench.sb3


class Checkpoints(BaseCallback):
    """After every env step, lets the run evaluate when a checkpoint is due."""

    def __init__(self, run: spp_bench.Run) -> None:
        super().__init__()
        self.run = run

    def _policy(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        actions, _ = self.model.predict(obs, deterministic=False)
        return np.asarray(actions)

    def _on_step(self) -> bool:
        for rec in self.run.after_step(self._policy):
            print(
                f"[{self.run.total_steps:>9,}] {rec['split']}: success "
                f"{rec['success_rate']:.3f}, resets {rec['total_resets']}"
            )
        return not self.run.done


def main() -> None:
    p = argparse.ArgumentParser(description="SB3 PPO on an spp_bench task")
    p.add_argument("--task", default="spp")
    p.add_argument("--regime", default="ours-std")
    p.add_argument("--splits", default="train,pos-ood")
    p.add_argument("--train-steps", type=int, default=200_000)
    p.add_argument("--eval-every", type=int, default=50_000)
    p.add_argument("--episodes", type=int, default=None)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--out", default="runs")
    p.add_argument("--run-id", default=None)
    a = p.parse_args()
    envs = spp_bench.VectorEnv(a.task, regime=a.regime, autoreset_mode="same-step")
    run = spp_bench.Run(
        a.out,
        envs,
        "sb3-ppo",
        a.splits.split(","),
        a.eval_every,
        a.train_steps,
        run_id=a.run_id,
        episodes=a.episodes,
        agent_params={"library": "stable-baselines3", "policy": "MultiInputPolicy"},
    )
    run.reset(seed=a.seed)
    vec = spp_bench.sb3.wrap(envs)
    model = PPO("MultiInputPolicy", vec, n_steps=128, batch_size=512, seed=a.seed, verbose=0)
    # SB3 resets the env at the start of learn(): the run seed is kept, so the run continues
    # from its K initial resets (the harness started it above).
    model.learn(total_timesteps=a.train_steps + envs.num_envs, callback=Checkpoints(run))
    complete = run.close()
    c = envs.counters
    print(
        f"{run.total_steps:,} steps, {c['resets']} resets {c['resets_by_cause']}; "
        f"run folder {run.path} ({'complete' if complete else 'partial'})"
    )


if __name__ == "__main__":
    main()
