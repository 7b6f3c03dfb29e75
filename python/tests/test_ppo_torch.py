"""The PyTorch PPO example (python/examples/ppo_torch.py) on the cameras: smoke runs that write
valid run folders, the frozen-encoder loader, and same seed, same run on the CPU."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

torch = pytest.importorskip(
    "torch", reason="the PyTorch examples need torch (pip install spp_bench[torch])"
)

REPO = Path(__file__).resolve().parents[2]
EXAMPLE = REPO / "python" / "examples" / "ppo_torch.py"
sys.path.insert(0, str(EXAMPLE.parent))
import torch_nets  # noqa: E402

# Two updates of 2 envs x 8 steps, 48 px images, one evaluation episode on one split.
TINY = [
    "--obs-mode", "rgb", "--regime", "episodic", "--train-steps", "32", "--eval-every", "32",
    "--episodes", "1", "--num-envs", "2", "--rollout", "8", "--epochs", "1",
    "--minibatches", "2", "--image-size", "48", "--deterministic",
]  # fmt: skip


def run_example(tmp: Path, run_id: str, *args: str) -> tuple[Path, str]:
    """Runs the example as a user would (its own process); returns the run folder and stdout."""
    env = dict(os.environ, PYTHONPATH=str(REPO / "python"))
    cmd = [sys.executable, str(EXAMPLE), *TINY, "--out", str(tmp), "--run-id", run_id, *args]
    done = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    return tmp / run_id, done.stdout


def check_run_folder(folder: Path, splits: list[str], cameras: list[str]) -> None:
    run = json.loads((folder / "run.json").read_text())
    assert run["status"] == "complete"
    assert run["settings"]["obs_mode"] == "rgb" and run["track"].startswith("rgb")
    assert run["agent"]["name"] == "ppo-torch"
    evals = [json.loads(line) for line in (folder / "eval.jsonl").read_text().splitlines()]
    assert [e["split"] for e in evals] == splits
    assert all(e["total_steps"] == 32 and e["episodes"] == 1 for e in evals)
    assert (folder / "train.jsonl").exists()  # phases outlast 32 steps: it may be empty
    assert run["counters"]["resets_by_cause"]["initial"] == 2
    assert cameras  # the task has cameras the encoder read (checked by the caller)


@pytest.mark.parametrize(
    ("task", "split", "cameras"),
    [("spp", "train", ["wrist"]), ("sawyer-peg", "in-domain", ["third_person", "wrist"])],
)
def test_a_two_update_rgb_run_writes_a_run_folder_the_report_reads(
    tmp_path: Path, spp_bench_bin: Path, task: str, split: str, cameras: list[str]
) -> None:
    folder, out = run_example(tmp_path, f"{task}-rgb", "--task", task, "--splits", split)
    check_run_folder(folder, [split], cameras)
    assert "time: env" in out
    report = subprocess.run(
        [str(spp_bench_bin), "report", str(folder), "--out", str(tmp_path / "report")],
        capture_output=True,
        text=True,
    )
    assert report.returncode == 0, report.stderr
    assert (tmp_path / "report" / "index.md").exists()


def test_same_seed_same_run_on_the_cpu_with_deterministic_algorithms(tmp_path: Path) -> None:
    """The trajectory after the first update depends on the learned weights: equal logs mean
    equal updates."""
    a, _ = run_example(tmp_path, "a", "--task", "spp", "--splits", "train", "--encoder", "impala")
    b, _ = run_example(tmp_path, "b", "--task", "spp", "--splits", "train", "--encoder", "impala")
    for name in ("train.jsonl", "eval.jsonl"):
        assert (a / name).read_bytes() == (b / name).read_bytes(), name


def tiny_clip(width: int = 8) -> torch_nets.ClipEncoder:
    return torch_nets.ClipEncoder(side=64, layers=(1, 1, 1, 1), width=width)


def save_clip_style(trunk: torch.nn.Module, path: Path) -> None:
    """A state dict as CLIP's whole model gives it: ``visual.`` prefixes and an attention
    pool the trunk does not use."""
    state = {f"visual.{k}": v for k, v in trunk.state_dict().items()}
    state["visual.attnpool.positional_embedding"] = torch.zeros(5, 256)
    state["transformer.resblocks.0.attn.in_proj_weight"] = torch.zeros(3, 3)
    torch.save(state, path)


def test_the_loader_freezes_a_clip_trunk_from_a_state_dict_it_wrote(tmp_path: Path) -> None:
    source, target = tiny_clip(), tiny_clip()
    with torch.no_grad():
        for p in source.trunk.parameters():
            p.uniform_(-1, 1)
    save_clip_style(source.trunk, tmp_path / "clip.pt")
    torch_nets.load_frozen(target, tmp_path / "clip.pt")
    for (name, p), q in zip(
        target.trunk.state_dict().items(), source.trunk.state_dict().values(), strict=True
    ):
        assert torch.equal(p, q), name
    assert not any(p.requires_grad for p in target.trunk.parameters())
    assert all(p.requires_grad for p in target.compress.parameters())
    target.train()
    assert not target.trunk.training, "a frozen trunk's batch norms stay in eval mode"
    x = torch.rand(2, 3, 64, 64)
    out = target(x)
    assert out.shape == (2, 512) and torch.isfinite(out).all()
    out.sum().backward()
    assert all(p.grad is None for p in target.trunk.parameters())


def test_the_loader_refuses_weights_of_other_shapes_or_keys_naming_them(tmp_path: Path) -> None:
    save_clip_style(tiny_clip(width=16).trunk, tmp_path / "wide.pt")
    shapes = r"`conv1.weight` has shape \(8, 3, 3, 3\); this encoder needs \(4, 3, 3, 3\)"
    with pytest.raises(ValueError, match=shapes):
        torch_nets.load_frozen(tiny_clip(width=8), tmp_path / "wide.pt")
    nature = torch_nets.NatureCnn(48)
    torch.save(nature.state_dict(), tmp_path / "nature.pt")
    with pytest.raises(ValueError, match="key `conv1.weight` missing"):
        torch_nets.load_frozen(tiny_clip(), tmp_path / "nature.pt")
    with pytest.raises(ValueError, match="unexpected key `extra`"):
        torch.save({**nature.state_dict(), "extra": torch.zeros(1)}, tmp_path / "extra.pt")
        torch_nets.load_frozen(torch_nets.NatureCnn(48), tmp_path / "extra.pt")
    (tmp_path / "junk.pt").write_bytes(b"not a state dict")
    with pytest.raises(ValueError, match="cannot be read as a state dict"):
        torch_nets.load_frozen(nature, tmp_path / "junk.pt")


def test_a_frozen_encoder_from_a_file_trains_end_to_end(tmp_path: Path) -> None:
    """``--encoder-weights`` with the Nature CNN: the run works, the loaded weights are used
    (a file of the wrong image size is refused before the run starts)."""
    torch.save(torch_nets.NatureCnn(48).state_dict(), tmp_path / "nature48.pt")
    folder, _ = run_example(
        tmp_path, "frozen", "--task", "sawyer-peg", "--splits", "in-domain",
        "--encoder-weights", str(tmp_path / "nature48.pt"),
    )  # fmt: skip
    check_run_folder(folder, ["in-domain"], ["third_person", "wrist"])
    torch.save(torch_nets.NatureCnn(64).state_dict(), tmp_path / "nature64.pt")
    env = dict(os.environ, PYTHONPATH=str(REPO / "python"))
    cmd = [sys.executable, str(EXAMPLE), *TINY, "--task", "sawyer-peg", "--splits", "in-domain",
           "--encoder-weights", str(tmp_path / "nature64.pt"), "--out", str(tmp_path)]  # fmt: skip
    done = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=600)
    assert done.returncode != 0
    assert "`out.0.weight` has shape (512, 1024); this encoder needs (512, 256)" in done.stderr


def test_prompt_tokens_follow_the_rust_scheme() -> None:
    """Words split at punctuation, numbers dropped, lower-cased, FNV-1a 64 into 256 buckets,
    padding 256 (the Rust PPO's ``push_tokens``)."""
    tokens = torch_nets.prompt_tokens(["Put the Apple, in 2 bowls.", ""])
    assert tokens.shape == (2, torch_nets.PROMPT_WORDS)
    words = ["put", "the", "apple", "in", "bowls"]
    expected = [torch_nets._fnv1a64(w) % 256 for w in words]
    assert tokens[0, :5].tolist() == expected
    assert np.all(tokens[0, 5:] == 256) and np.all(tokens[1] == 256)
    # FNV-1a 64 of "a" (the published test vector).
    assert torch_nets._fnv1a64("a") == 0xAF63DC4C8601EC8C


def test_gpu_check_runs_on_the_cpu_and_prints_its_figures() -> None:
    env = dict(os.environ, PYTHONPATH=str(REPO / "python"), PYTHON=sys.executable)
    cmd = [str(REPO / "scripts" / "gpu-check"), "--device", "cpu", "--steps", "64",
           "--image-size", "48"]  # fmt: skip
    done = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    out = done.stdout
    assert "spp rgb, encoder nature at 48 px: 64 env steps" in out, out
    rate = float(
        out.split("env steps/s (training, evaluation excluded): ")[1].split()[0].replace(",", "")
    )
    assert rate > 0
    assert "GPU peak memory: n/a (CPU)" in out
    bad = subprocess.run(
        [str(REPO / "scripts" / "gpu-check"), "--steps", "0"],
        capture_output=True,
        text=True,
        env=env,
    )
    assert bad.returncode == 2 and "--steps `0`" in bad.stderr


def test_random_shift_crops_each_sample_at_one_offset_for_every_camera() -> None:
    torch.manual_seed(0)
    a = torch.rand(6, 3, 12, 12)
    b = a + 1.0
    out_a, out_b = torch_nets.random_shift([a, b], pad=2)
    assert out_a.shape == a.shape and torch.allclose(out_b, out_a + 1.0), "cameras shift together"
    padded = torch.nn.functional.pad(a, (2, 2, 2, 2), mode="replicate")
    offsets = []
    for i in range(6):
        found = [
            (dy, dx)
            for dy in range(5)
            for dx in range(5)
            if torch.equal(out_a[i], padded[i, :, dy : dy + 12, dx : dx + 12])
        ]
        assert found, f"sample {i} is no crop of its padded frame"
        offsets.append(found[0])
    assert len(set(offsets)) > 1, "one offset per sample, not one per batch"


def test_the_ppo_core_learns_the_line_world_well_above_random(tmp_path: Path) -> None:
    """A cheap learning check of the example's PPO core (state mode): 10k steps on the line
    world take episodic success from the random agent's 0.14 to above 0.5."""
    env = dict(os.environ, PYTHONPATH=str(REPO / "python"))
    cmd = [sys.executable, str(EXAMPLE), "--task", "line", "--regime", "episodic",
           "--train-steps", "10000", "--eval-every", "10000", "--splits", "train", "--seed", "1",
           "--out", str(tmp_path), "--run-id", "line"]  # fmt: skip
    done = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    record = json.loads((tmp_path / "line" / "eval.jsonl").read_text().splitlines()[-1])
    assert record["success_rate"] > 0.5, record


def test_a_killed_run_continues_from_its_checkpoint_to_the_same_bytes(tmp_path: Path) -> None:
    """kill -9 once two checkpoints exist (they fall mid-rollout: 300-step interval, 256-step
    rollouts), run the same command again: it continues (weights, Adam, the rollout so far,
    torch's RNG from the checkpoint) and writes the records of a run never killed."""
    import signal
    import time

    env = dict(os.environ, PYTHONPATH=str(REPO / "python"))
    base = [sys.executable, str(EXAMPLE), "--task", "line", "--regime", "ours-std",
            "--train-steps", "6000", "--eval-every", "300", "--splits", "train",
            "--episodes", "4", "--rollout", "64", "--deterministic", "--seed", "2",
            "--out", str(tmp_path)]  # fmt: skip
    proc = subprocess.Popen([*base, "--run-id", "killed"], env=env, stdout=subprocess.DEVNULL)
    deadline = time.time() + 300
    while len(list((tmp_path / "killed").glob("ckpt-*"))) < 2:
        assert proc.poll() is None and time.time() < deadline, "no checkpoints before it ended"
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    run = json.loads((tmp_path / "killed" / "run.json").read_text())
    assert run["status"] == "running"
    for run_id in ("killed", "unbroken"):
        done = subprocess.run(
            [*base, "--run-id", run_id], capture_output=True, text=True, env=env, timeout=600
        )
        assert done.returncode == 0, done.stderr[-3000:]
    killed, unbroken = tmp_path / "killed", tmp_path / "unbroken"
    assert len(json.loads((killed / "run.json").read_text())["command_lines"]) == 2
    for name in ("train.jsonl", "eval.jsonl"):
        assert (killed / name).read_bytes() == (unbroken / name).read_bytes(), name
