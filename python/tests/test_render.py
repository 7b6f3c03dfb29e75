"""``render_mode="rgb_array"``: a frame of the scene, the same pixels an rgb-mode env's camera
sees, at no cost to the numbers; Gymnasium's ``RecordVideo`` writes a video of it."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import spp_bench


def test_a_state_mode_frame_is_the_rgb_mode_camera_image_at_the_same_step() -> None:
    """The viewer twin restores the env's state: its frame equals what an rgb-mode env, same
    seed and actions, observes, pixel for pixel, and the rewards agree."""
    state = gym.make("spp_bench/SPP-v2", render_mode="rgb_array")
    rgb = gym.make("spp_bench/SPP-v2", obs_mode="rgb")
    state.reset(seed=3)
    obs, _ = rgb.reset(seed=3)
    assert np.array_equal(state.render(), obs["wrist"])
    state.action_space.seed(0)
    for _ in range(12):
        action = state.action_space.sample()
        _, r_state, *_ = state.step(action)
        obs, r_rgb, *_ = rgb.step(action)
        frame = state.render()
        assert frame.dtype == np.uint8 and frame.shape == obs["wrist"].shape
        assert np.array_equal(frame, obs["wrist"]) and r_state == r_rgb
    state.close()
    rgb.close()


def test_rendering_changes_no_number() -> None:
    def trajectory(render: bool) -> tuple[list[np.ndarray], dict]:
        envs = spp_bench.VectorEnv(
            "sawyer-peg", 2, seed=4, render_mode="rgb_array" if render else None
        )
        envs.reset(seed=4)
        envs.action_space.seed(1)
        states = []
        for _ in range(30):
            obs, *_ = envs.step(envs.action_space.sample())
            states.append(obs["state"].copy())
            if render:
                frames = envs.render()
                assert frames is not None and len(frames) == 2
                assert all(f.shape == (84, 84, 3) for f in frames)
        counters = envs.counters
        envs.close()
        return states, counters

    plain, rendered = trajectory(False), trajectory(True)
    assert all(np.array_equal(a, b) for a, b in zip(plain[0], rendered[0], strict=True))
    assert plain[1] == rendered[1]


@pytest.mark.parametrize(
    ("gym_id", "shape"),
    [
        ("spp_bench/SawyerPeg-v3", (84, 84, 3)),
        ("spp_bench/ObjectNav-v1", (224, 224, 3)),
        ("spp_bench/Line-v1", (4, 16, 3)),
    ],
)
def test_every_task_renders_its_first_camera(gym_id: str, shape: tuple[int, ...]) -> None:
    env = gym.make(gym_id, render_mode="rgb_array")
    assert env.metadata["render_modes"] == ["rgb_array"] and env.metadata["render_fps"] > 0
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == shape and frame.std() > 0  # a scene, not a blank frame
    env.close()


def test_no_render_mode_renders_none_and_bad_modes_are_refused() -> None:
    env = gym.make("spp_bench/Line-v1")
    env.reset(seed=0)
    assert env.render() is None
    env.close()
    with pytest.raises(ValueError, match="accepted: None, 'rgb_array'"):
        spp_bench.VectorEnv("line", 2, render_mode="human")
    with pytest.raises(ValueError, match="render_mode 'ansi'"):
        gym.make("spp_bench/Line-v1", render_mode="ansi")
    envs = spp_bench.VectorEnv("line", 2, render_mode="rgb_array")
    with pytest.raises(RuntimeError, match="reset"):
        envs.render()
    envs.close()


def test_record_video_writes_a_video_of_the_scene(tmp_path: Path) -> None:
    """Gymnasium's ``RecordVideo`` (what CleanRL's ``--capture-video`` wraps) as it is."""
    pytest.importorskip("moviepy", reason="RecordVideo needs moviepy (scripts/python-venv)")
    env = gym.wrappers.RecordVideo(
        gym.make("spp_bench/SawyerPeg-v3", render_mode="rgb_array"),
        str(tmp_path),
        episode_trigger=lambda episode: True,
        video_length=20,
        disable_logger=True,
    )
    env.reset(seed=1)
    for _ in range(25):
        *_, terminated, truncated, _ = env.step(env.action_space.sample())
        if terminated or truncated:
            env.reset()
    env.close()
    videos = list(tmp_path.glob("*.mp4"))
    assert videos and videos[0].stat().st_size > 1000, videos
