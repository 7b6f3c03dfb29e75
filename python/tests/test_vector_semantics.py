"""Phases, autoreset modes, reset causes and requests, as the Rust harness counts them."""

from __future__ import annotations

import numpy as np
import pytest

import spp_bench

STAY = 1  # the line world's "stay" action


def stay(envs: spp_bench.VectorEnv) -> np.ndarray:
    return np.full(envs.num_envs, STAY)


def run_to_phase_end(envs: spp_bench.VectorEnv, limit: int = 400):
    for t in range(limit):
        out = envs.step(stay(envs))
        if (out[2] | out[3]).any():
            return t, out
    raise AssertionError("no phase ended")


def test_next_step_resolves_the_end_on_the_following_step_without_stepping_the_env() -> None:
    envs = spp_bench.VectorEnv("line", 2, regime="episodic", seed=1)
    envs.reset(seed=1)
    t, (obs_end, _, term, trunc, info) = run_to_phase_end(envs)
    ended = term | trunc
    assert "reset" not in info, "next-step mode resolves at the next call"
    steps_before = envs.total_steps
    obs, reward, term2, trunc2, info2 = envs.step(stay(envs))
    assert (reward[ended] == 0).all() and not (term2 | trunc2)[ended].any()
    assert not info2["_success"][ended].any(), "an env resolving its end does not step"
    assert envs.total_steps == steps_before + int((~ended).sum())
    assert info2["_reset"][ended].all() and info2["reset"][ended].all()
    assert (info2["reset_cause"][ended] == "regime").all(), "episodic resets every phase"
    assert envs.counters["resets_by_cause"]["regime"] == int(ended.sum())


def test_same_step_resolves_at_once_and_returns_the_final_observation() -> None:
    nxt = spp_bench.VectorEnv("line", 2, regime="episodic", seed=4)
    same = spp_bench.VectorEnv("line", 2, regime="episodic", seed=4, autoreset_mode="same-step")
    nxt.reset(seed=4)
    same.reset(seed=4)
    for _ in range(400):
        a = stay(nxt)
        obs_n, _, tn, trn, _ = nxt.step(a)
        obs_s, _, ts, trs, info = same.step(a)
        if (tn | trn).any():
            break
    ended = np.flatnonzero(tn | trn)
    assert ((ts | trs) == (tn | trn)).all()
    assert info["_final_obs"][ended].all() and info["_reset"][ended].all()
    for i in ended:
        final = info["final_obs"][i]
        for key in ("proprio", "goal"):
            assert np.array_equal(final[key], obs_n[key][i]), key
    # After the end, same-step already shows the next phase's start.
    assert same.counters["phases"] == len(ended)


def test_request_reset_is_an_agent_reset_at_the_next_phase_end() -> None:
    envs = spp_bench.VectorEnv("line", 2, regime="periodic-inf", seed=2)
    envs.reset(seed=2)
    envs.request_reset([1])
    run_to_phase_end(envs)
    _, _, _, _, info = envs.step(stay(envs))
    assert info["reset_cause"][1] == "agent" and not info["reset"][0]
    by_cause = envs.counters["resets_by_cause"]
    assert by_cause == {"initial": 2, "regime": 0, "agent": 1, "ground_truth": 0, "fault": 0}
    assert envs.env_counters[1]["resets"] == 2


def test_reset_with_a_mask_requests_agent_resets_and_keeps_the_run() -> None:
    envs = spp_bench.VectorEnv("line", 3, regime="periodic-inf", seed=2)
    envs.reset(seed=2)
    envs.step(stay(envs))
    obs, info = envs.reset(options={"reset_mask": np.array([True, False, True])})
    assert info["reset_requested"].tolist() == [True, False, True]
    assert envs.total_steps == 3, "a reset request is not a new run"
    run_to_phase_end(envs)
    envs.step(stay(envs))
    assert envs.counters["resets_by_cause"]["agent"] == 2


def test_a_new_seed_starts_a_new_run_with_k_initial_resets() -> None:
    envs = spp_bench.VectorEnv("line", 3, regime="episodic")
    envs.reset(seed=5)
    run_to_phase_end(envs)
    envs.reset(seed=6)
    assert envs.counters["resets"] == 3 and envs.total_steps == 0


def test_single_env_reset_after_a_phase_end_continues_without_a_reset() -> None:
    env = spp_bench.Env("line", regime="periodic-inf")
    env.reset(seed=0)
    done = False
    while not done:
        _, _, term, trunc, info = env.step(STAY)
        done = term or trunc
    with pytest.raises(RuntimeError, match="call reset"):
        env.step(STAY)
    _, info = env.reset()
    assert info["reset"] is False, "a phase end is not a reset"
    assert env.counters["resets"] == 1 and env.counters["phases"] == 1


def test_ground_truth_resets_are_reported_as_such() -> None:
    envs = spp_bench.VectorEnv("line", 4, regime="fb-rl-gt", seed=9, autoreset_mode="same-step")
    envs.reset(seed=9)
    left = np.zeros(4, dtype=np.int64)
    causes: set[str] = set()
    for _ in range(200):
        _, _, _, _, info = envs.step(left)
        if "_reset_cause" in info:
            causes |= set(info["reset_cause"][info["_reset_cause"]])
    assert "ground-truth" in causes
    assert envs.counters["resets_by_cause"]["ground_truth"] > 0
