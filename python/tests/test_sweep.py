"""Sweeps on a local Ray (num_cpus=2): grids expand and are checked before any trial, each
trial's run folder equals the CLI's, and a sweep with a killed trial restores to the same
records as an uninterrupted one."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest

ray = pytest.importorskip("ray", reason="the sweep tests need ray[tune] (scripts/python-venv)")

# pytest-xdist (scripts/test-all runs `-n auto --dist loadgroup`): every test that starts a Ray
# cluster runs on one worker, one after another, never two clusters at once.
pytestmark = pytest.mark.xdist_group("ray")

from spp_bench import sweep  # noqa: E402
from spp_bench.sweep.__main__ import main as sweep_main  # noqa: E402

HELPERS = Path(__file__).resolve().parent / "sweep_helpers"

LINE = {
    "name": "line-test",
    "task": "line",
    "splits": ["train", "far"],
    "agent": "ppo",
    "regime": ["periodic-1k", "ours-std"],
    "seed": [1, 2],
    "train_steps": 3000,
    "eval_every": 1000,
    "episodes": 8,
}


@pytest.fixture(scope="module")
def local_ray():
    """One local Ray with two CPUs for the module."""
    ray.init(num_cpus=2, include_dashboard=False, logging_level="ERROR")
    yield
    ray.shutdown()


def _records(root: Path) -> tuple[bytes, bytes]:
    return (root / "train.jsonl").read_bytes(), (root / "eval.jsonl").read_bytes()


def _cli_run(bin_path: Path, out: Path, p: sweep.Point) -> Path:
    args = [
        str(bin_path), "run", "--task", p.task, "--split", ",".join(p.splits),
        "--agent", p.agent, "--regime", p.regime, "--seed", str(p.seed),
        "--train-steps", str(p.train_steps), "--eval-every", str(p.eval_every),
        "--episodes", str(p.episodes), "--threads", "1", "--out", str(out),
        "--run-id", p.run_id, "--quiet",
    ]  # fmt: skip
    done = subprocess.run(args, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return out / p.run_id


def test_a_grid_expands_to_every_combination_with_unique_run_ids() -> None:
    grid = sweep.expand(LINE)
    assert len(grid.points) == 4
    assert [p.run_id for p in grid.points] == [
        "line-ppo-periodic-1k-s1",
        "line-ppo-periodic-1k-s2",
        "line-ppo-ours-std-s1",
        "line-ppo-ours-std-s2",
    ]
    two = sweep.expand(
        {
            "task": "line",
            "regime": "episodic",
            "splits": ["train"],
            "experiment": [{"agent_options": {"lr": 1e-3}}, {"agent_options": {"lr": 3e-4}}],
        }
    )
    assert [p.run_id for p in two.points] == ["line-ppo-episodic-s0", "line-ppo-episodic-s0-2"]
    assert two.points[0].agent_options == (("lr", "0.001"),)
    assert sweep.expand(LINE).fingerprint() == grid.fingerprint()
    assert sweep.expand({**LINE, "seed": [1, 3]}).fingerprint() != grid.fingerprint()


@pytest.mark.parametrize(
    "bad, message",
    [
        ({"regimes": ["episodic"]}, "unknown key 'regimes'"),
        ({"seed": ["1"]}, "seed = '1' is str; expected int"),
        ({"splits": ["train", "train"]}, "split `train` is given twice"),
        ({"regime": []}, "regime is an empty list"),
    ],
)
def test_malformed_grids_are_refused_with_the_key(bad: dict, message: str) -> None:
    with pytest.raises(sweep.GridError, match=message):
        sweep.expand({**LINE, **bad})


def test_a_grid_file_that_is_not_toml_names_the_file(tmp_path: Path) -> None:
    path = tmp_path / "g.toml"
    path.write_text("task = [unclosed")
    with pytest.raises(sweep.GridError, match="g.toml: not TOML"):
        sweep.load(path)


@pytest.mark.parametrize(
    "bad, message",
    [
        ({"regime": ["ours-std", "ours-sdt"]}, "regime=ours-sdt.*ours-std"),
        ({"agent": "pop"}, "agent=pop.*ppo"),
        ({"splits": ["train", "near"]}, "near.*far"),
        ({"agent": "python:nowhere_module:train"}, "cannot import nowhere_module"),
    ],
)
def test_a_bad_grid_point_is_refused_before_ray_starts(
    tmp_path: Path, bad: dict, message: str
) -> None:
    assert not ray.is_initialized()
    grid = sweep.expand({**LINE, **bad})
    with pytest.raises(sweep.GridError, match=f"grid point .*{message}"):
        sweep.run_sweep(grid, tmp_path / "s", printer=None)
    assert not ray.is_initialized(), "Ray was started for a grid that cannot run"
    assert not (tmp_path / "s").exists()


def test_the_command_line_refuses_a_bad_grid_with_status_2(tmp_path: Path, capsys) -> None:
    path = tmp_path / "g.toml"
    path.write_text('task = "line"\nsplits = ["train"]\nregime = "episodic"\nagent = "nope"\n')
    assert sweep_main([str(path), "--out", str(tmp_path / "s")]) == 2
    assert "grid point task=line, agent=nope" in capsys.readouterr().err


def test_each_trial_writes_the_clis_run_folder(
    tmp_path: Path, spp_bench_bin: Path, local_ray
) -> None:
    grid = sweep.expand(LINE)
    result = sweep.run_sweep(grid, tmp_path / "sweep", max_concurrent=2, printer=None)
    assert result.ok, result.trials
    state = json.loads((tmp_path / "sweep" / "sweep.json").read_text())
    assert state["versions"]["ray"] == ray.__version__
    assert {t["state"] for t in state["trials"].values()} == {"TERMINATED"}
    for p in grid.points:
        ours = tmp_path / "sweep" / p.run_id
        cli = _cli_run(spp_bench_bin, tmp_path / "cli", p)
        assert _records(ours) == _records(cli), p.run_id
        run = json.loads((ours / "run.json").read_text())
        assert run["status"] == "complete" and run["settings"]["seed"] == p.seed
        # Every checkpoint reached Tune (3 checkpoints x 2 splits).
        assert state["trials"][p.run_id]["last"]["checkpoint"] == 3
        assert set(state["trials"][p.run_id]["last"]) >= {"success/train", "success/far"}
    # The end of a sweep: its table and the CLI's report.
    table, index = sweep.write_summary(sweep.SweepState.load(tmp_path / "sweep"))
    assert "line-ppo-ours-std-s2" in table and "success far" in table
    assert index is not None and index.exists()
    assert (index.parent / "success_vs_resets_line-v1_far.png").exists()
    # A sweep directory holds one grid.
    with pytest.raises(sweep.GridError, match="another grid"):
        sweep.run_sweep(sweep.expand({**LINE, "seed": [3]}), tmp_path / "sweep", printer=None)
    # Run again, everything is complete: nothing is trained or rewritten.
    before = {p.run_id: _records(tmp_path / "sweep" / p.run_id) for p in grid.points}
    again = sweep.run_sweep(grid, tmp_path / "sweep", resume=True, printer=None)
    assert again.ok
    assert before == {p.run_id: _records(tmp_path / "sweep" / p.run_id) for p in grid.points}


def test_a_killed_trial_restores_to_the_uninterrupted_records(
    tmp_path: Path, spp_bench_bin: Path, local_ray
) -> None:
    spec = {**LINE, "regime": "ours-std", "seed": 1, "interrupt_at_step": 1700}
    grid = sweep.expand(spec)
    first = sweep.run_sweep(grid, tmp_path / "sweep", max_failures=0, printer=None)
    (rid,) = first.trials
    assert first.trials[rid]["state"] == "ERROR"
    assert "interrupted at" in first.trials[rid]["error"]
    run_dir = tmp_path / "sweep" / rid
    assert json.loads((run_dir / "run.json").read_text())["status"] == "running"
    restored = sweep.run_sweep(grid, tmp_path / "sweep", resume=True, printer=None)
    assert restored.ok
    assert restored.trials[rid]["attempts"] == 2
    cli = _cli_run(spp_bench_bin, tmp_path / "cli", grid.points[0])
    assert _records(run_dir) == _records(cli)
    run = json.loads((run_dir / "run.json").read_text())
    assert len(run["command_lines"]) == 2  # started, then resumed


def test_a_python_trainer_trial_retried_after_a_crash_equals_an_uncrashed_one(
    tmp_path: Path, local_ray
) -> None:
    trainer = f"python:{HELPERS / 'numpy_trainer.py'}:train"
    base = {
        "task": "line",
        "splits": ["train"],
        "agent": trainer,
        "regime": "periodic-1k",
        "seed": 4,
        "train_steps": 2000,
        "eval_every": 1000,
        "episodes": 6,
    }
    crash = {"crash_at_step": "1500", "marker": str(tmp_path / "marker")}
    grid = sweep.expand({**base, "experiment": [{}, {"agent_options": crash}]})
    result = sweep.run_sweep(grid, tmp_path / "sweep", max_failures=1, printer=None)
    assert result.ok, result.trials
    plain, crashed = (tmp_path / "sweep" / p.run_id for p in grid.points)
    assert (tmp_path / "marker").exists(), "the first attempt did not crash"
    assert result.trials[grid.points[1].run_id]["attempts"] == 2
    assert _records(plain) == _records(crashed)
    run = json.loads((crashed / "run.json").read_text())
    assert run["driver"] == "python" and run["agent"]["name"] == "numpy-random"
    assert len(run["command_lines"]) == 1  # no save/load: the retry started over


def test_a_python_trainer_with_save_and_load_resumes_mid_run(tmp_path: Path, local_ray) -> None:
    trainer = f"python:{HELPERS / 'numpy_trainer.py'}:train"
    base = {
        "task": "line",
        "splits": ["train"],
        "agent": trainer,
        "regime": "periodic-1k",
        "seed": 4,
        "train_steps": 3000,
        "eval_every": 1000,
        "episodes": 6,
    }
    crash = {"crash_at_step": "2500", "marker": str(tmp_path / "marker"), "resumable": "1"}
    grid = sweep.expand(
        {**base, "experiment": [{"agent_options": {"resumable": "1"}}, {"agent_options": crash}]}
    )
    result = sweep.run_sweep(grid, tmp_path / "sweep", max_failures=1, printer=None)
    assert result.ok, result.trials
    plain, crashed = (tmp_path / "sweep" / p.run_id for p in grid.points)
    assert (tmp_path / "marker").exists(), "the first attempt did not crash"
    assert _records(plain) == _records(crashed)
    run = json.loads((crashed / "run.json").read_text())
    assert len(run["command_lines"]) == 2  # started, then resumed from ckpt-2000


def test_the_torch_rgb_ppo_example_runs_as_a_sweep_trainer(tmp_path: Path, local_ray) -> None:
    """python/examples/ppo_torch.py's ``train`` on camera observations, loaded by path."""
    example = Path(__file__).resolve().parents[2] / "python" / "examples" / "ppo_torch.py"
    grid = sweep.expand(
        {
            "task": "sawyer-peg",
            "splits": ["in-domain"],
            "agent": f"python:{example}:train",
            "regime": "episodic",
            "obs_mode": "rgb",
            "seed": 1,
            "envs": 2,
            "train_steps": 16,
            "eval_every": 16,
            "episodes": 1,
            "agent_options": {
                "rollout": "8",
                "epochs": "1",
                "minibatches": "2",
                "image_size": "48",
                "encoder": "impala",
            },
        }
    )
    result = sweep.run_sweep(grid, tmp_path / "sweep", max_failures=0, printer=None)
    assert result.ok, result.trials
    run = json.loads((tmp_path / "sweep" / grid.points[0].run_id / "run.json").read_text())
    assert run["status"] == "complete" and run["settings"]["obs_mode"] == "rgb"
    assert run["agent"]["name"] == "ppo-torch" and run["agent"]["params"]["encoder"] == "impala"


@pytest.mark.parametrize(
    "path",
    sorted((Path(__file__).resolve().parents[2] / "examples" / "sweeps").glob("*.toml")),
    ids=lambda p: p.name,
)
def test_every_example_grid_expands_and_names_a_loadable_trainer(path: Path) -> None:
    grid = sweep.load(path)
    assert grid.points
    for p in grid.points:
        if p.python_agent:
            from spp_bench.sweep.trial import load_trainer

            assert callable(load_trainer(p.agent, path.parent))
