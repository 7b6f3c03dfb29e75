"""The same seed and actions give the same observations, bit for bit, for any thread count."""

from __future__ import annotations

import numpy as np

import spp_bench


def seeded_space_rollout(task: str, k: int, threads: int, obs_mode: str = "state") -> bytes:
    import gymnasium as gym

    out = []
    envs = spp_bench.VectorEnv(task, k, regime="ours-std", threads=threads, obs_mode=obs_mode)
    space = gym.vector.utils.batch_space(envs.single_action_space, k)
    space.seed(123)
    obs, _ = envs.reset(seed=11)
    out.append(b"".join(v.tobytes() for _, v in sorted(obs.items())))
    for _ in range(40):
        obs, reward, *_ = envs.step(space.sample())
        out.append(b"".join(v.tobytes() for _, v in sorted(obs.items())) + reward.tobytes())
    envs.close()
    return b"".join(out)


def test_same_seed_same_actions_same_bytes_in_state_mode() -> None:
    a = seeded_space_rollout("spp", 4, 1)
    b = seeded_space_rollout("spp", 4, 1)
    assert a == b


def test_thread_count_does_not_change_a_single_bit() -> None:
    assert seeded_space_rollout("sawyer-peg", 4, 1) == seeded_space_rollout("sawyer-peg", 4, 2)


def test_camera_observations_are_identical_across_threads() -> None:
    a = seeded_space_rollout("sawyer-peg", 2, 1, obs_mode="rgb")
    b = seeded_space_rollout("sawyer-peg", 2, 2, obs_mode="rgb")
    assert a == b


def test_another_seed_gives_another_start() -> None:
    envs = spp_bench.VectorEnv("spp", 2)
    first, _ = envs.reset(seed=1)
    second, _ = envs.reset(seed=2)
    assert not np.array_equal(first["state"], second["state"])
