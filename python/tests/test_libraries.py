"""The RL libraries researchers use, with the registered ids as they are (no project adapter)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np

import spp_bench  # noqa: F401  (registers the ids)


def test_gymnasium_sync_vector_env_over_gym_make_with_flatten_observation() -> None:
    """What CleanRL's scripts build: ``SyncVectorEnv`` of ``gym.make`` thunks wrapped in
    ``FlattenObservation`` and ``RecordEpisodeStatistics``; a phase end is an episode end,
    Gymnasium's next-step autoreset calls ``reset()``, and the regime decides the reset."""

    def thunk() -> gym.Env:
        env = gym.make("spp_bench/Line-v1", regime="episodic")
        env = gym.wrappers.FlattenObservation(env)
        return gym.wrappers.RecordEpisodeStatistics(env)

    envs = gym.vector.SyncVectorEnv([thunk for _ in range(2)])
    assert isinstance(envs.single_observation_space, gym.spaces.Box)
    obs, _ = envs.reset(seed=1)
    assert obs.shape == (2, envs.single_observation_space.shape[0])
    episodes = 0
    for _ in range(400):
        obs, reward, terminated, truncated, info = envs.step(envs.action_space.sample())
        assert obs.shape[0] == 2 and np.all(np.isfinite(obs))
        if "episode" in info:
            episodes += int(info["_episode"].sum())
    assert episodes >= 2
    counters = [e.unwrapped.counters for e in envs.envs]
    for c in counters:
        # Each gym.make env is its own run: one initial reset, then the episodic regime's.
        by = c["resets_by_cause"]
        assert by["initial"] == 1 and by["regime"] >= 1, c
        assert c["resets"] == by["initial"] + by["regime"], c
    envs.close()
