"""A split with its own evaluation interval (``Run(split_eval_every=...)``): evaluated only at
the checkpoints on it and at the last, recorded in ``run.json``, kept across a resume, and
refused (before any run folder) when it names a split the run does not evaluate or is not a
multiple of ``eval_every``."""

from __future__ import annotations

import json
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import spp_bench


def _train(out: Path, run_id: str, steps: int, resume: bool | str = False) -> spp_bench.Run:
    envs = gym.make_vec("spp_bench/Line-v1", num_envs=2, regime="periodic-200")
    rng = np.random.default_rng(0)

    def policy(obs: dict) -> np.ndarray:
        return rng.integers(0, 2, size=len(obs["state"]))

    run = spp_bench.Run(
        out,
        envs,
        agent_name="random",
        splits=["train", "far"],
        eval_every=200,
        train_steps=steps,
        split_eval_every={"far": 400},
        episodes=2,
        run_id=run_id,
        resume=resume,
    )
    run.reset(seed=3)
    while not run.done:
        envs.step(rng.integers(0, 2, size=2))
        run.after_step(policy)
    run.close()
    envs.close()
    return run


def _evaluated(root: Path) -> list[tuple[int, str]]:
    lines = (root / "eval.jsonl").read_text().splitlines()
    return [(r["checkpoint"], r["split"]) for r in map(json.loads, lines)]


def test_a_split_is_evaluated_on_its_interval_and_at_the_end(tmp_path: Path) -> None:
    run = _train(tmp_path, "r", 1100)
    done = _evaluated(tmp_path / "r")
    assert [c for c, s in done if s == "train"] == [1, 2, 3, 4, 5, 6]
    assert [c for c, s in done if s == "far"] == [2, 4, 6]
    assert [(r["checkpoint"], r["split"]) for r in run.evaluations] == done
    settings = json.loads((tmp_path / "r" / "run.json").read_text())["settings"]
    assert settings["split_eval_every"] == {"far": 400}


def test_bad_intervals_are_refused_before_any_folder(tmp_path: Path) -> None:
    envs = gym.make_vec("spp_bench/Line-v1", num_envs=2)
    for every, words in (({"near": 400}, ["`near`", "train, far"]), ({"far": 300}, ["far=300"])):
        run = spp_bench.Run(
            tmp_path, envs, "x", ["train", "far"], 200, 1000, split_eval_every=every
        )
        with pytest.raises(ValueError) as e:
            run.reset(seed=0)
        assert all(w in str(e.value) for w in words), str(e.value)
    envs.close()
    assert list(tmp_path.iterdir()) == []


def test_a_grid_takes_split_intervals_and_grids_without_keep_their_fingerprint() -> None:
    from spp_bench.sweep import grid

    base = {"task": "line", "splits": ["train", "far"], "regime": "episodic", "eval_every": 200}
    plain = grid.expand(base)
    assert "split_eval_every" not in plain.points[0].to_json()
    sparse = grid.expand({**base, "split_eval_every": {"far": 400}})
    point = sparse.points[0]
    assert point.split_eval_every == (("far", 400),)
    assert grid.Point.from_json(point.to_json()) == point
    assert point.plan(Path("out"))["split_eval_every"] == [["far", 400]]
    assert sparse.fingerprint() != plain.fingerprint()
