"""Bad input is a Python exception naming the bad value and the accepted ones."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.error import ClosedEnvironmentError

import spp_bench


@pytest.fixture
def envs() -> spp_bench.VectorEnv:
    e = spp_bench.VectorEnv("line", 3, regime="episodic")
    e.reset(seed=0)
    return e


def test_unknown_task_split_regime_and_mode_name_the_closest(envs) -> None:
    with pytest.raises(ValueError, match=r"unknown task `lin`.*did you mean `line`"):
        spp_bench.VectorEnv("lin", 1)
    with pytest.raises(ValueError, match=r"split of task `line` `farr` \(did you mean `far`"):
        spp_bench.VectorEnv("line", 1, split="farr")
    with pytest.raises(ValueError, match=r"episode start `backward`; accepted: reset, solved"):
        spp_bench.VectorEnv("line", 1, start="backward")
    with pytest.raises(ValueError, match=r"ours-sdt"):
        spp_bench.VectorEnv("line", 1, regime="ours-sdt")
    with pytest.raises(ValueError, match=r"accepted: state, rgb"):
        spp_bench.VectorEnv("line", 1, obs_mode="depth")
    with pytest.raises(ValueError, match=r"slip"):
        spp_bench.VectorEnv("line", 1, options={"slipp": 0.2})
    with pytest.raises(ValueError, match=r"autoreset_mode .Disabled. is not supported"):
        spp_bench.VectorEnv("line", 1, autoreset_mode="Disabled")


def test_wrong_action_shape_dtype_and_range(envs) -> None:
    with pytest.raises(ValueError, match=r"shape \(2,\), expected \(3,\)"):
        envs.step(np.array([1, 1]))
    with pytest.raises(TypeError, match=r"dtype float64.*integers in 0..2"):
        envs.step(np.array([1.0, 1.0, 1.0]))
    with pytest.raises(TypeError, match=r"dtype bool"):
        envs.step(np.array([True, False, True]))
    with pytest.raises(ValueError, match=r"action 7 of env 1 .*accepted: 0..2"):
        envs.step(np.array([1, 7, 1]))
    with pytest.raises(ValueError, match=r"action -1 of env 0"):
        envs.step(np.array([-1, 1, 1]))
    with pytest.raises(TypeError, match=r"dtype float64"):
        envs.step(np.array([np.nan, 1, 1]))
    # The env is still usable after refused actions.
    envs.step(np.array([1, 1, 1], dtype=np.int8))


def test_multi_discrete_rows_are_checked() -> None:
    env = spp_bench.VectorEnv("sawyer-peg", 2)
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"expected \(2, 4\)"):
        env.step(np.zeros((2, 3), dtype=np.int64))
    with pytest.raises(ValueError, match=r"coordinate 3.*accepted: 0..6"):
        env.step(np.array([[3, 3, 3, 3], [3, 3, 3, 9]]))


def test_bad_counts_seeds_and_ids(envs) -> None:
    with pytest.raises(ValueError, match=r"num_envs = 0"):
        spp_bench.VectorEnv("line", 0)
    with pytest.raises(ValueError, match=r"seed -3"):
        envs.reset(seed=-3)
    with pytest.raises(ValueError, match=r"env id 5 is out of range; accepted: 0..2"):
        envs.request_reset([5])
    with pytest.raises(ValueError, match=r"reset_mask must be a bool array of shape \(3,\)"):
        envs.reset(options={"reset_mask": np.array([True])})
    with pytest.raises(ValueError, match=r"unknown reset options"):
        envs.reset(options={"mask": 1})


def test_stepping_before_reset_or_after_close_raises() -> None:
    env = spp_bench.VectorEnv("line", 2)
    with pytest.raises(RuntimeError, match=r"reset\(\)"):
        env.step(np.ones(2, dtype=np.int64))
    env.reset(seed=0)
    env.close()
    with pytest.raises(ClosedEnvironmentError):
        env.step(np.ones(2, dtype=np.int64))
    with pytest.raises(ClosedEnvironmentError):
        _ = env.counters


def test_a_refused_run_leaves_no_folder(tmp_path: Path) -> None:
    envs = spp_bench.VectorEnv("line", 2)
    run = spp_bench.Run(tmp_path, envs, "x", ["farr"], 100, 200, run_id="bad")
    with pytest.raises(ValueError, match=r"did you mean `far`"):
        run.reset(seed=0)
    assert not (tmp_path / "bad").exists()
    run = spp_bench.Run(
        tmp_path, spp_bench.VectorEnv("line", 2), "x", ["far"], 100, 200, run_id="a/b"
    )
    with pytest.raises(ValueError, match=r"run id `a/b`"):
        run.reset(seed=0)
    assert list(tmp_path.iterdir()) == []


def test_a_policy_exception_reaches_the_caller_unchanged() -> None:
    def broken(obs):
        raise KeyError("my bug")

    with pytest.raises(KeyError, match="my bug"):
        spp_bench.evaluate(broken, "line", "train", episodes=3)
    with pytest.raises(TypeError, match="dtype float64"):
        spp_bench.evaluate(lambda obs: np.zeros(len(obs["goal"])), "line", "train", episodes=3)
    with pytest.raises(TypeError, match="policy must be a callable"):
        spp_bench.evaluate(42, "line", "train", episodes=3)


def test_gym_make_passes_bad_kwargs_through_as_errors() -> None:
    with pytest.raises(ValueError, match="did you mean"):
        gym.make_vec("spp_bench/Line-v1", num_envs=2, regime="episodc")


def test_count_bounds_are_rusts_in_every_entry_point() -> None:
    """One place for the bounds (``spp_runner::limits``): the vector env and ``evaluate``
    refuse what the CLI refuses, in the same words."""
    from spp_bench import vector

    assert (vector.MAX_ENVS, vector.MAX_THREADS, vector.MAX_EPISODES) == (4096, 512, 100_000)
    with pytest.raises(ValueError, match=r"threads = 513; accepted: 1\.\.=512"):
        spp_bench.VectorEnv("line", 1, threads=513)
    with pytest.raises(ValueError, match=r"num_envs = 4097; accepted: 1\.\.=4096"):
        spp_bench.VectorEnv("line", 4097)
    with pytest.raises(ValueError, match=r"threads = 513; accepted: 1\.\.=512"):
        spp_bench.evaluate("random", "line", "train", episodes=1, threads=513)
    with pytest.raises(ValueError, match=r"episodes = 100001; accepted: 1\.\.=100000 per split"):
        spp_bench.evaluate("random", "line", "train", episodes=100_001)
