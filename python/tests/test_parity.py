"""A Python-driven run equals the CLI's: the same records, byte for byte."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest

import spp_bench

# (golden run, task, K, regime, seed, threads, splits, train steps, eval every, episodes)
CASES = [
    ("line-ours-std", "line", 4, "ours-std", 7, 1, ["train", "far"], 6000, 3000, 20),
    ("line-periodic", "line", 4, "periodic-1k", 2, 2, ["train"], 4000, 2000, 10),
    ("spp-ours-std", "spp", 16, "ours-std", 3, 2, ["train", "pos-ood"], 9600, 4800, 4),
]


def _comparable(run_json: Path) -> dict:
    record = json.loads(run_json.read_text())
    for key in ("started_at", "finished_at", "command_lines", "commits", "cpus", "driver"):
        record.pop(key, None)
    record["provenance"].pop("git_commit", None)
    return record


def replay_random_agent(out: Path, case: tuple) -> Path:
    """Drives a run from Python with the Rust random agent's actions."""
    run_id, task, k, regime, seed, threads, splits, steps, every, episodes = case
    envs = spp_bench.VectorEnv(
        task, k, regime=regime, seed=seed, threads=threads, autoreset_mode="same-step"
    )
    run = spp_bench.Run(out, envs, "random", splits, every, steps, run_id=run_id, episodes=episodes)
    run.reset(seed=seed)
    while not run.done:
        envs.step(envs.sample_agent_actions())
        run.after_step("random")
    assert run.close()
    envs.close()
    assert run.path is not None
    return run.path


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_python_driven_run_writes_the_clis_records(tmp_path: Path, golden: Path, case) -> None:
    path = replay_random_agent(tmp_path, case)
    want = golden / case[0]
    for name in ("train.jsonl", "eval.jsonl"):
        assert (path / name).read_bytes() == (want / name).read_bytes(), name
    assert _comparable(path / "run.json") == json.loads((want / "run.json").read_text())
    assert json.loads((path / "run.json").read_text())["driver"] == "python"


def test_counters_equal_the_clis_run_json(golden: Path) -> None:
    envs = spp_bench.VectorEnv("line", 4, regime="ours-std", seed=7, autoreset_mode="same-step")
    envs.reset(seed=7)
    while envs.total_steps < 6000:
        envs.step(envs.sample_agent_actions())
    cli = json.loads((golden / "line-ours-std" / "run.json").read_text())["counters"]
    assert envs.counters == cli


def test_spp_bench_submit_and_report_accept_a_python_run(
    tmp_path: Path, spp_bench_bin: Path
) -> None:
    official = ("line-official", "line", 4, "ours-std", 1, 1, ["train", "far"], 2000, 1000, None)
    path = replay_random_agent(tmp_path / "runs", official)
    entries = tmp_path / "entries"
    submit = subprocess.run(
        [
            str(spp_bench_bin),
            "submit",
            "--name",
            "python-random",
            "--entries",
            str(entries),
            str(path),
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert submit.returncode == 0, submit.stderr
    entry = json.loads((entries / "python-random.json").read_text())
    assert entry, "empty leaderboard entry"
    report = subprocess.run(
        [str(spp_bench_bin), "report", str(path), "--out", str(tmp_path / "report")],
        capture_output=True,
        text=True,
        check=False,
    )
    assert report.returncode == 0, report.stderr
    assert any((tmp_path / "report").iterdir())


def test_an_agent_reading_the_oracle_channel_is_marked_privileged(tmp_path: Path) -> None:
    envs = spp_bench.VectorEnv("line", 2, autoreset_mode="same-step")
    run = spp_bench.Run(
        tmp_path, envs, "peeker", ["far"], 100, 100, run_id="p", episodes=2, privileged_agent=True
    )
    run.reset(seed=0)
    while not run.done:
        envs.privileged_states()
        envs.step(envs.sample_agent_actions())
        run.after_step("random")
    run.close()
    record = json.loads((tmp_path / "p" / "run.json").read_text())
    assert record["privileged_agent"] is True and record["status"] == "complete"
