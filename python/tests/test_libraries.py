"""The RL libraries researchers use, with the registered ids as they are (no project adapter)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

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


def test_stable_baselines3_as_it_is_make_vec_env_check_env_and_ppo() -> None:
    """SB3's own ``make_vec_env`` (it asks for ``render_mode="rgb_array"`` first),
    ``check_env`` and PPO with ``MultiInputPolicy``, over the registered ids, no adapter."""
    sb3 = pytest.importorskip("stable_baselines3", reason="needs stable-baselines3")
    from stable_baselines3.common.env_checker import check_env
    from stable_baselines3.common.env_util import make_vec_env

    for gym_id in ("spp_bench/Line-v1", "spp_bench/SawyerPeg-v3"):
        env = gym.make(gym_id)
        check_env(env, warn=False)
        env.close()
    vec = make_vec_env("spp_bench/Line-v1", n_envs=2, seed=3, env_kwargs={"regime": "episodic"})
    assert vec.render_mode == "rgb_array"
    model = sb3.PPO("MultiInputPolicy", vec, n_steps=64, batch_size=64, n_epochs=1, seed=0)
    model.learn(256)
    assert model.num_timesteps >= 256
    assert vec.render().ndim == 3  # SB3 tiles the envs' frames
    runs = [e.unwrapped.counters for e in vec.envs]
    assert all(c["resets_by_cause"]["initial"] == 1 and c["env_steps"] >= 128 for c in runs)
    vec.close()
