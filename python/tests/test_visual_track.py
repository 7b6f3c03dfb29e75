"""The CPU visual track: native camera sizes (``camera_px``), the oracle's actions for
pretraining data, the pretrained encoder (bit-exact regeneration, bundle checks) and the
frozen-encoder learner (cached features, same seed same bytes, bad weights refused before a
run folder exists)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import spp_bench

torch = pytest.importorskip(
    "torch", reason="the PyTorch examples need torch (pip install spp_bench[torch])"
)

REPO = Path(__file__).resolve().parents[2]
EXAMPLES = REPO / "python" / "examples"
sys.path.insert(0, str(EXAMPLES))
import pretrain_encoder  # noqa: E402
import torch_nets  # noqa: E402

# A pretraining small enough for a test: 96 frames of 40 px, one pass.
TINY_PRETRAIN = ["--camera-px", "40", "--frames", "96", "--heldout", "32", "--epochs", "1",
                 "--batch", "32", "--shift", "2"]  # fmt: skip


def pretrain(tmp: Path, name: str, task: str = "spp", *extra: str) -> Path:
    """A tiny pretraining into ``tmp/name/encoder.pt`` (torch's archive names the file, so
    runs that are compared byte for byte share the file name)."""
    (tmp / name).mkdir()
    out = tmp / name / "encoder.pt"
    pretrain_encoder.main(["--task", task, *TINY_PRETRAIN, *extra, "--out", str(out)])
    return out


@pytest.mark.parametrize(("task", "side"), [("spp", 48), ("sawyer-peg", 40)])
def test_cameras_render_natively_at_the_asked_size(task: str, side: int) -> None:
    envs = spp_bench.VectorEnv(
        task, num_envs=2, obs_mode="rgb", options={"camera_px": side}, threads=1
    )
    obs, _ = envs.reset(seed=3)
    cameras = [k for k, v in obs.items() if v.dtype == np.uint8]
    assert cameras
    for c in cameras:
        assert obs[c].shape == (2, side, side, 3)
        assert envs.single_observation_space[c].shape == (side, side, 3)
        assert obs[c].std() > 1.0, "a real frame, not a blank"
    envs.close()


def test_a_camera_size_outside_the_range_is_refused_naming_it() -> None:
    for bad in ("8", "1024", "sixty"):
        with pytest.raises(ValueError, match=rf"camera_px.*`{bad}`.*16\.\.=512"):
            spp_bench.VectorEnv("spp", num_envs=1, obs_mode="rgb", options={"camera_px": bad})


def test_the_oracle_acts_from_its_own_stream_and_needs_a_reset() -> None:
    envs = spp_bench.VectorEnv("sawyer-peg", num_envs=3, threads=1, seed=5)
    with pytest.raises(RuntimeError, match="reset"):
        envs.oracle_actions()
    envs.reset(seed=5)
    a = envs.oracle_actions()
    assert a.shape == (3, 4) and a.dtype == np.int64
    twin = spp_bench.VectorEnv("sawyer-peg", num_envs=3, threads=1, seed=5)
    twin.reset(seed=5)
    np.testing.assert_array_equal(twin.oracle_actions(), a)
    # Stepping with the oracle's actions moves the scene as the oracle wants: same run twice.
    for _ in range(5):
        o1, *_ = envs.step(envs.oracle_actions())
        o2, *_ = twin.step(twin.oracle_actions())
        np.testing.assert_array_equal(o1["state"], o2["state"])
    envs.close()
    twin.close()


def test_pretraining_regenerates_bit_exact_and_its_bundle_loads(tmp_path: Path) -> None:
    a = pretrain(tmp_path, "a")
    b = pretrain(tmp_path, "b")
    assert a.read_bytes() == b.read_bytes()
    meta = torch_nets.read_bundle_meta(a)
    assert meta is not None
    assert meta["task"] == "spp" and meta["image_size"] == 40 and meta["encoder"] == "pretrained"
    assert len(meta["heldout_r2"]) == len(pretrain_encoder.LABELS["spp"])
    encoder = torch_nets.PretrainedCnn(40)
    torch_nets.load_frozen(encoder, a, {"task": "spp", "image_size": 40})
    assert not any(p.requires_grad for p in encoder.trunk.parameters())
    assert all(p.requires_grad for p in encoder.compress.parameters())
    # Another seed gives other weights (the seed reaches both the data and the training).
    c = pretrain(tmp_path, "c", "spp", "--seed", "2")
    assert c.read_bytes() != a.read_bytes()


def test_a_bundle_of_another_task_or_size_is_refused_naming_both(tmp_path: Path) -> None:
    path = tmp_path / "enc.pt"
    torch_nets.save_bundle(path, torch_nets.SmallTrunk(), {"task": "spp", "image_size": 64})
    with pytest.raises(ValueError, match=r"made for task 'spp', this run has task 'sawyer-peg'"):
        torch_nets.load_frozen(torch_nets.PretrainedCnn(64), path, {"task": "sawyer-peg"})
    with pytest.raises(ValueError, match=r"made for image_size 64, this run has image_size 84"):
        torch_nets.load_frozen(torch_nets.PretrainedCnn(84), path, {"image_size": 84})


def test_frozen_features_are_cached_and_the_head_reads_them() -> None:
    torch.manual_seed(0)
    enc = torch_nets.ObsEncoder(["wrist"], 5, "pretrained", 48, use_prompt=False)
    frames = torch.randint(0, 255, (4, 3, 48, 48), dtype=torch.uint8)
    vector = torch.zeros(4, 5)
    direct = enc({"wrist": frames}, vector, None)
    enc.cached.add("wrist")  # as freeze() marks it
    cached = enc.features({"wrist": frames})["wrist"]
    assert cached.dtype == torch.float32 and cached.shape == (4, 32 * 2 * 2)
    torch.testing.assert_close(enc({"wrist": cached}, vector, None), direct, rtol=0, atol=0)


EXAMPLE = EXAMPLES / "ppo_torch.py"
TINY_RUN = [
    "--obs-mode", "rgb", "--regime", "ours-std", "--train-steps", "64", "--eval-every", "32",
    "--episodes", "1", "--num-envs", "2", "--rollout", "16", "--epochs", "2",
    "--minibatches", "2", "--deterministic", "--option", "camera_px=40", "--encoder", "pretrained",
]  # fmt: skip


def run_learner(tmp: Path, run_id: str, *args: str) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, PYTHONPATH=str(REPO / "python"))
    cmd = [sys.executable, str(EXAMPLE), *TINY_RUN, "--out", str(tmp), "--run-id", run_id, *args]
    return subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=600)


def test_the_frozen_encoder_learner_writes_the_same_bytes_for_the_same_seed(
    tmp_path: Path,
) -> None:
    weights = pretrain(tmp_path, "spp40")
    runs = []
    for run_id in ("a", "b"):
        done = run_learner(
            tmp_path, run_id, "--task", "spp", "--splits", "train,vis-ood",
            "--encoder-weights", str(weights),
        )  # fmt: skip
        assert done.returncode == 0, done.stderr[-3000:]
        assert "encode" in done.stdout
        runs.append(tmp_path / run_id)
    for name in ("train.jsonl", "eval.jsonl"):
        assert (runs[0] / name).read_bytes() == (runs[1] / name).read_bytes(), name
    assert (runs[0] / "eval.jsonl").read_text().count('"split"') == 2 * 2  # at 32 and 64 steps


def test_weights_of_another_task_are_refused_before_a_run_folder_exists(tmp_path: Path) -> None:
    weights = pretrain(tmp_path, "spp40")
    done = run_learner(
        tmp_path, "peg", "--task", "sawyer-peg", "--splits", "in-domain",
        "--encoder-weights", str(weights),
    )  # fmt: skip
    assert done.returncode != 0
    assert "made for task 'spp', this run has task 'sawyer-peg'" in done.stderr
    assert not (tmp_path / "peg").exists()
    missing = run_learner(tmp_path, "none", "--task", "spp", "--splits", "train")
    assert missing.returncode != 0
    assert "encoder pretrained is a frozen pretrained trunk: give encoder_weights" in missing.stderr
    assert not (tmp_path / "none").exists()


def test_gpu_check_runs_the_visual_track_on_the_cpu(tmp_path: Path) -> None:
    weights = pretrain(tmp_path, "spp40")
    env = dict(os.environ, PYTHONPATH=str(REPO / "python"), PYTHON=sys.executable)
    cmd = [str(REPO / "scripts" / "gpu-check"), "--device", "cpu", "--steps", "64",
           "--encoder", "pretrained", "--encoder-weights", str(weights), "--camera-px", "40",
           "--image-size", "40"]  # fmt: skip
    done = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    assert "spp rgb, encoder pretrained at 40 px: 64 env steps" in done.stdout, done.stdout
    assert "  encode " in done.stdout


def test_channel_shuffle_permutes_each_frames_colours_and_nothing_else() -> None:
    gen = torch.Generator().manual_seed(0)
    x = torch.rand(64, 3, 8, 8)
    y = pretrain_encoder.augment(x, 0, 0.0, gen, shuffle=True)
    orders = set()
    for a, b in zip(x, y, strict=True):
        match = [next(i for i in range(3) if torch.equal(b[c], a[i])) for c in range(3)]
        assert sorted(match) == [0, 1, 2]
        orders.add(tuple(match))
    assert len(orders) == 6, "all six channel orders are drawn"
    plain = pretrain_encoder.augment(x, 0, 0.0, torch.Generator().manual_seed(0))
    assert torch.equal(plain, x.clamp(0, 1)), "no shuffle, no shift, no jitter: the frames"
