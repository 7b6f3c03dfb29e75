"""The ``oracle-reset`` regime from Python: a ``Run`` driven from Python writes the CLI's own
records (the scripted returns and their counter included), in a track of its own."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import spp_bench


def test_a_python_run_under_oracle_reset_writes_the_clis_records(
    tmp_path: Path, spp_bench_bin: Path
) -> None:
    args = dict(task="line", k=2, seed=3, steps=1000, every=500, episodes=5)
    cli = subprocess.run(
        [
            str(spp_bench_bin), "run", "--task", "line", "--split", "far", "--agent", "random",
            "--regime", "oracle-reset", "--envs", "2", "--seed", "3", "--threads", "1",
            "--train-steps", "1000", "--eval-every", "500", "--episodes", "5",
            "--out", str(tmp_path / "cli"), "--run-id", "r", "--quiet",
        ],
        capture_output=True,
        text=True,
        check=False,
    )  # fmt: skip
    assert cli.returncode == 0, cli.stderr
    envs = spp_bench.VectorEnv(
        args["task"], 2, regime="oracle-reset", seed=3, threads=1, autoreset_mode="same-step"
    )
    run = spp_bench.Run(tmp_path / "py", envs, "random", ["far"], 500, 1000, run_id="r", episodes=5)
    run.reset(seed=3)
    while not run.done:
        envs.step(envs.sample_agent_actions())
        run.after_step("random")
    assert run.close()
    scripted = envs.counters["scripted"]
    envs.close()
    for name in ("train.jsonl", "eval.jsonl"):
        py = (tmp_path / "py" / "r" / name).read_bytes()
        assert py == (tmp_path / "cli" / "r" / name).read_bytes(), name
    record = json.loads((tmp_path / "py" / "r" / "run.json").read_text())
    assert record["track"] == "state/custom+oracle-reset"
    assert record["counters"]["scripted"] == scripted
    assert scripted["returns"] == record["counters"]["phases"] > 0
    assert scripted["return_steps"] > 0


def test_a_run_refuses_a_data_collection_env(tmp_path: Path) -> None:
    import pytest

    for kwargs, text in (
        ({"split": "far"}, "training split `train`"),
        ({"start": "solved"}, "start"),
    ):
        envs = spp_bench.VectorEnv("line", 2, autoreset_mode="same-step", **kwargs)
        run = spp_bench.Run(tmp_path, envs, "random", ["far"], 100, 100, run_id="x", episodes=2)
        with pytest.raises(ValueError, match=text):
            run.reset(seed=0)
        envs.close()
    assert not (tmp_path / "x").exists(), "nothing written"
