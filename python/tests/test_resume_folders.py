"""Python-driven runs and their folders: ``resume="auto"`` on a complete run, refusals (a
complete run, a CLI run, a missing run id or mode, another build), checkpoint pruning and the
numpy RNG checkpoint helpers (split from test_resume.py, which keeps the stop-and-continue
tests)."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest
from resume_helpers import driver
from resume_helpers.driver import drive
from resume_helpers.folders import checkpoints as _checkpoints
from resume_helpers.folders import steps_of as _steps
from resume_helpers.folders import stop_at as _stop_at

import spp_bench


def _folder_bytes(root: Path) -> dict[str, bytes]:
    files = sorted(p for p in root.rglob("*") if p.is_file())
    return {str(p.relative_to(root)): p.read_bytes() for p in files}


def test_resume_auto_hands_a_complete_run_back_finished_and_writes_nothing(
    tmp_path: Path,
) -> None:
    done = drive(tmp_path, "done", "rust-random", resume=False)
    before = _folder_bytes(done)
    # a kill after the records were sealed, then "run it again": the same driver, resume="auto"
    with pytest.warns(UserWarning, match="complete run"):
        again = drive(tmp_path, "done", "rust-random")
    assert again == done and _folder_bytes(done) == before
    envs = driver.make_envs()
    run = driver.make_run(tmp_path, envs, "rust-random", run_id="done", resume="auto")
    with pytest.warns(UserWarning, match="nothing is trained"):
        _, info = run.reset()
    assert run.done and run.complete_before and info["complete"]
    assert run.after_step("random") == [] and run.close()
    lines = (done / "eval.jsonl").read_text().splitlines()
    assert run.evaluations == [json.loads(line) for line in lines]
    envs.close()
    assert _folder_bytes(done) == before
    # other settings are still refused, naming the field
    envs = driver.make_envs()
    other = driver.make_run(
        tmp_path, envs, "rust-random", run_id="done", resume="auto", train_steps=8_000
    )
    with pytest.raises(ValueError, match="train_steps"):
        other.reset()
    envs.close()
    assert _folder_bytes(done) == before


def test_resume_refuses_a_complete_run_and_a_cli_run(tmp_path: Path, spp_bench_bin: Path) -> None:
    drive(tmp_path, "done", "rust-random", resume=False)
    envs = driver.make_envs()
    run = driver.make_run(
        tmp_path,
        envs,
        "rust-random",
        run_id="done",
        resume=True,
    )
    with pytest.raises(ValueError, match="complete run"):
        run.reset()
    subprocess.run(
        [
            str(spp_bench_bin),
            "run",
            "--task",
            "line",
            "--split",
            "train",
            "--agent",
            "random",
            "--regime",
            "ours-std",
            "--train-steps",
            "4000",
            "--eval-every",
            "2000",
            "--envs",
            "4",
            "--out",
            str(tmp_path),
            "--run-id",
            "cli",
            "--quiet",
            "--interrupt-at-step",
            "3000",
        ],
        capture_output=True,
        check=False,
        timeout=120,
    )
    assert (tmp_path / "cli" / "run.json").exists()
    # Whichever build wrote it: the refusal is about the driver.
    run = spp_bench.Run(
        tmp_path,
        envs,
        "random",
        ["train"],
        2000,
        4000,
        run_id="cli",
        resume=True,
        allow_commit_change=True,
    )
    with pytest.raises(ValueError, match="spp-bench run --resume"):
        run.reset()
    envs.close()


def test_resume_needs_a_run_id_and_a_known_mode(tmp_path: Path) -> None:
    envs = spp_bench.VectorEnv("line", 2, seed=0)
    with pytest.raises(ValueError, match="run_id"):
        spp_bench.Run(tmp_path, envs, "a", ["train"], 100, 200, resume="auto")
    with pytest.raises(ValueError, match="accepted: False, True, 'auto'"):
        spp_bench.Run(tmp_path, envs, "a", ["train"], 100, 200, run_id="x", resume="yes")
    with pytest.raises(FileNotFoundError, match="no run.json"):
        spp_bench.Run(tmp_path, envs, "a", ["train"], 100, 200, run_id="x", resume=True).reset()
    with pytest.raises(ValueError, match="keep_checkpoints = 0"):
        spp_bench.Run(
            tmp_path, envs, "a", ["train"], 100, 200, run_id="y", keep_checkpoints=0
        ).reset(seed=0)
    envs.close()


def test_keep_checkpoints_prunes_the_older_ones(tmp_path: Path) -> None:
    path = _stop_at(tmp_path, "p", "rust-random", 1)  # creates the folder with all kept
    envs = driver.make_envs()
    run = driver.make_run(
        tmp_path,
        envs,
        "rust-random",
        run_id="p",
        resume=True,
        keep_checkpoints=2,
    )
    run.reset()
    while run.total_steps < 9_000:
        envs.step(envs.sample_agent_actions())
        run.after_step("random")
    envs.close()
    kept = _checkpoints(path)
    assert len(kept) == 2 and 8_000 <= _steps(kept[-1]) < 9_000
    assert 6_000 <= _steps(kept[0]) < 8_000
    assert json.loads((path / "run.json").read_text())["keep_checkpoints"] == 2


def test_numpy_rng_io_round_trips_generator_states(tmp_path: Path) -> None:
    from spp_bench.checkpoint import numpy_rng_io

    g = np.random.default_rng(1)
    save, load = numpy_rng_io({"g": g})
    save(str(tmp_path))
    first = g.random(3)
    load(str(tmp_path))
    assert np.array_equal(g.random(3), first)
    with pytest.raises(KeyError, match="'h'"):
        numpy_rng_io({"h": g})[1](str(tmp_path))
