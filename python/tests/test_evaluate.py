"""``evaluate`` runs the CLI's seeded evaluation with Python or Rust policies."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

import spp_bench


def test_rust_random_policy_reproduces_the_clis_evaluation(golden: Path) -> None:
    cli = [json.loads(line) for line in (golden / "line-ours-std" / "eval.jsonl").open()]
    far = next(r for r in cli if r["split"] == "far")
    record = spp_bench.evaluate("random", "line", "far", episodes=20)
    assert record["episode_success"] == far["episode_success"]
    assert record["mean_return"] == far["mean_return"]


def test_oracle_solves_the_line_world_and_a_python_policy_is_batched() -> None:
    oracle = spp_bench.evaluate("oracle", "line", "train", episodes=20)
    assert oracle["success_rate"] == 1.0
    seen: list[int] = []

    def right(obs: dict[str, np.ndarray]) -> np.ndarray:
        seen.append(len(obs["goal"]))
        return np.full(len(obs["goal"]), 2)

    record = spp_bench.evaluate(right, "line", "train", episodes=20)
    assert max(seen) == 16, "16 episodes run in lockstep"
    assert record["episodes"] == 20 and 0.0 <= record["success_rate"] <= 1.0


def test_seeded_policies_are_reproducible() -> None:
    def sampled(obs, seeds, episode_start):
        return np.array([np.random.default_rng(int(s)).integers(0, 3) for s in seeds])

    a = spp_bench.evaluate(sampled, "line", "far", episodes=12)
    b = spp_bench.evaluate(sampled, "line", "far", episodes=12)
    assert a == b


def test_a_four_argument_policy_gets_each_episodes_prompt() -> None:
    """Prompts are text, so not in ``obs``: a policy taking a fourth argument gets each
    episode's instruction, as ``info["prompt"]`` gives it in training."""
    seen: list[list[str]] = []

    def reads_prompts(obs, seeds, episode_start, prompts):
        assert isinstance(prompts, list) and len(prompts) == len(seeds)
        seen.append(list(prompts))
        return np.zeros(len(seeds), dtype=np.int64)

    spp_bench.evaluate(reads_prompts, "spp", "train", episodes=2)
    envs = spp_bench.VectorEnv("spp", 1)
    _, info = envs.reset(seed=1)
    assert seen and all(isinstance(p, str) and p for batch in seen for p in batch)
    # SPP's prompts name the object and the container, e.g. "put the ... in the ...".
    assert all(p.split()[0] == str(info["prompt"][0]).split()[0] for p in seen[0])
