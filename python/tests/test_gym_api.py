"""Gymnasium's own checks and registration."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import spp_bench


def test_import_registers_every_task_with_its_rust_version() -> None:
    ids = spp_bench.env_ids()
    assert set(ids) == {
        "spp_bench/SPP-v2",
        "spp_bench/SawyerPeg-v3",
        "spp_bench/ObjectNav-v1",
        "spp_bench/Line-v1",
    }
    for gym_id in ids:
        assert gym_id in gym.registry


@pytest.mark.parametrize(
    "gym_id",
    ["spp_bench/Line-v1", "spp_bench/SPP-v2", "spp_bench/SawyerPeg-v3", "spp_bench/ObjectNav-v1"],
)
def test_check_env_passes_in_state_mode(gym_id: str) -> None:
    env = gym.make(gym_id, regime="ours-std", render_mode="rgb_array")
    check_env(env.unwrapped)  # with its render check
    env.close()


def test_check_env_passes_with_cameras() -> None:
    env = gym.make("spp_bench/SawyerPeg-v3", obs_mode="rgb", render_mode="rgb_array")
    check_env(env.unwrapped)
    obs, _ = env.reset(seed=3)
    for cam in ("third_person", "wrist"):
        assert obs[cam].shape == (84, 84, 3) and obs[cam].dtype == np.uint8
        assert obs[cam].std() > 5, f"{cam} image is blank"
    env.close()


def test_make_vec_builds_k_envs_in_rust_with_batched_spaces() -> None:
    envs = gym.make_vec("spp_bench/SPP-v2", num_envs=16, split="train", regime="ours-std")
    assert isinstance(envs, spp_bench.VectorEnv) and envs.num_envs == 16
    assert envs.metadata["autoreset_mode"] == gym.vector.AutoresetMode.NEXT_STEP
    obs, info = envs.reset(seed=1)
    assert obs in envs.observation_space
    assert (info["reset_cause"] == "initial").all() and info["prompt"][0].startswith("P")
    assert envs.counters["resets_by_cause"]["initial"] == 16
    obs, rewards, terminated, truncated, info = envs.step(envs.action_space.sample())
    assert obs["proprio"].shape == (16, 4) and rewards.dtype == np.float64
    assert obs["state"].shape == (16, 6)
    assert terminated.shape == truncated.shape == (16,)
    assert info["_success"].all() and info["goal_kind"][0] == "task"
    envs.close()


def test_default_num_envs_is_the_task_protocol_k() -> None:
    envs = spp_bench.VectorEnv("sawyer-peg")
    assert envs.num_envs == 8
    envs.close()


def test_the_state_vector_is_in_every_state_mode_observation_and_never_in_rgb() -> None:
    envs = spp_bench.VectorEnv("sawyer-peg", 2)
    assert envs.single_observation_space["state"].shape == (40,)
    obs, _ = envs.reset(seed=0)
    assert obs["state"].shape == (2, 40) and obs in envs.observation_space
    # Four stacked frames of (tool centre, finger opening, peg, goal), newest first; after a
    # reset all four are the first frame.
    frames = obs["state"].reshape(2, 4, 10)
    assert np.array_equal(frames[:, 0], frames[:, 3])
    assert np.allclose(frames[:, 0, :3], obs["proprio"][:, :3])
    obs, *_ = envs.step(np.full((2, 4), 6, dtype=np.int64))  # up, right, forward, open
    frames = obs["state"].reshape(2, 4, 10)
    assert not np.array_equal(frames[:, 0], frames[:, 1])
    assert np.array_equal(frames[:, 1], frames[:, 3])
    envs.close()
    rgb = spp_bench.VectorEnv("sawyer-peg", 1, obs_mode="rgb")
    assert "state" not in rgb.single_observation_space.spaces
    rgb.close()


def test_a_camera_env_without_xdg_runtime_dir_prints_no_driver_error(tmp_path: Path) -> None:
    """lavapipe wants ``XDG_RUNTIME_DIR``; where it is unset the renderer points it at a
    private folder first, so the first rgb env prints nothing (the CLI's path is the same)."""
    env = {k: v for k, v in os.environ.items() if k != "XDG_RUNTIME_DIR"}
    env["TMPDIR"] = str(tmp_path)
    code = (
        "import gymnasium as gym, spp_bench\n"
        "e = gym.make_vec('spp_bench/SawyerPeg-v3', num_envs=1, obs_mode='rgb', threads=1)\n"
        "obs, _ = e.reset(seed=1)\n"
        "assert obs['wrist'].shape == (1, 84, 84, 3)\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0, done.stderr
    assert "XDG_RUNTIME_DIR" not in done.stderr, done.stderr
    made = [p for p in tmp_path.iterdir() if p.name.startswith("spp-bench-xdg-")]
    assert len(made) == 1 and (made[0].stat().st_mode & 0o777) == 0o700


def test_the_seed_enters_through_reset_as_in_gymnasium() -> None:
    """Gymnasium's one seed door: ``reset(seed=...)``. The same seed gives the same data
    (Gymnasium's own ``data_equivalence``), whatever the env saw before; a constructor seed is
    deprecated and only stands in for a first unseeded ``reset()``."""
    from gymnasium.utils.env_checker import data_equivalence

    def rollout(envs: gym.vector.VectorEnv, seed: int | None) -> list:
        out = [envs.reset(seed=seed)[0]]
        envs.action_space.seed(7)
        for _ in range(30):
            out.append(envs.step(envs.action_space.sample())[:4])
        return out

    a = gym.make_vec("spp_bench/Line-v1", num_envs=3, regime="periodic-100")
    b = gym.make_vec("spp_bench/Line-v1", num_envs=3, regime="periodic-100")
    rollout(b, 99)  # another run first: the seed given to reset decides, not the history
    assert data_equivalence(rollout(a, 5), rollout(b, 5))
    assert not data_equivalence(rollout(a, 5), rollout(b, 6))
    with pytest.warns(DeprecationWarning, match=r"reset\(seed=\.\.\.\)"):
        old = spp_bench.VectorEnv("line", 3, regime="periodic-100", seed=5)
    assert data_equivalence(rollout(old, None), rollout(a, 5)), "the deprecated seed still works"
    unseeded = gym.make_vec("spp_bench/Line-v1", num_envs=3, regime="periodic-100")
    assert data_equivalence(rollout(unseeded, None), rollout(a, 0)), "unseeded: run seed 0"
    for envs in (a, b, old, unseeded):
        envs.close()
