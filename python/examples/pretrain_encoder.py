"""Pretrains the frozen image encoder of the CPU visual track (``ppo_torch.py --encoder
pretrained``) on frames of a task's **training split**, deterministically.

    python python/examples/pretrain_encoder.py --task spp --camera-px 64 \\
        --out python/examples/encoders/spp-64.pt

The paper's SPP agent reads a frozen pretrained backbone (CLIP RN50); no hub weights reach
this machine, so the benchmark makes its own, in three steps:

1. **Collect** ``--frames`` frames: the protocol's K envs of the training split in rgb mode at
   ``--camera-px``, episodic resets, every step each env acting with the task's scripted
   oracle (probability ``--oracle-share``) or a uniformly random action, drawn from a numpy
   generator seeded by ``--seed`` (the envs' own streams derive from it too). Each frame is
   labelled with what the simulator knows it shows (:func:`targets`): SPP, the object and the
   container relative to the hand and whether the object is held; Sawyer-Peg, the peg's
   centre and head relative to the tool centre and whether it is held (the box stands still
   in training, so its position is no label).
   Every camera of the task contributes its frames with the same labels.
2. **Train** :class:`torch_nets.SmallTrunk` with a linear head on the standardised labels
   (mean squared error, Adam, ``--epochs`` passes in minibatches shuffled by a seeded torch
   generator), each frame augmented in every pass: DrQ's random shift (``--shift`` pixels)
   and a photometric jitter (per-frame brightness, contrast and per-channel gains of up to
   ``--jitter``), so Vis-OoD's colours and lights are not an input it never saw.
3. **Write** the trunk's state dict as an encoder bundle (``torch_nets.save_bundle``: task,
   image size, encoder, how it was made, the held-out fit) that ``--encoder-weights`` loads
   and checks. A held-out set (frames of another seed, ``--heldout`` of them) reports R^2 per
   label.

On one thread (``--threads 1``, the default) the same arguments write the same bytes.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

sys.path.insert(0, str(Path(__file__).resolve().parent))
import torch_nets  # noqa: E402

import spp_bench  # noqa: E402

#: Label names per task (what :func:`targets` returns, in order).
LABELS = {
    "spp": [
        "obj-hand x",
        "obj-hand y",
        "obj-hand z",
        "box-hand x",
        "box-hand y",
        "box-hand z",
        "held",
    ],  # fmt: skip
    "sawyer-peg": [
        "peg-tcp x",
        "peg-tcp y",
        "peg-tcp z",
        "head-tcp x",
        "head-tcp y",
        "head-tcp z",
        "held",
    ],  # fmt: skip
}


def targets(task: str, obs: dict[str, np.ndarray], privileged: np.ndarray) -> np.ndarray:
    """What each env's frame shows, from its privileged state (``VectorEnv.privileged_states``)
    and the observation, ``float32 (K, len(LABELS[task]))``.

    SPP (privileged: base x, lift, arm, yaw, held, object, object half extents, container,
    ...; ``goal``'s first three values: the hand in polar coordinates around the base): the
    object and the container centre minus the hand, in the base's frame, and held.
    Sawyer-Peg (privileged: tool centre, opening, held, peg centre, peg head, ...): peg
    centre and head minus the tool centre, and held.
    """
    p = privileged.astype(np.float64)
    if task == "spp":
        r, theta, z = (obs["goal"][:, i].astype(np.float64) for i in range(3))
        hand = np.stack([r * np.cos(theta), r * np.sin(theta), z], axis=1)
        base = np.stack([p[:, 0], np.zeros(len(p)), np.zeros(len(p))], axis=1)
        obj = p[:, 5:8] - base - hand
        box = p[:, 11:14] - base - hand
        out = np.concatenate([obj, box, p[:, 4:5]], axis=1)
    elif task == "sawyer-peg":
        tcp = p[:, 0:3]
        out = np.concatenate([p[:, 5:8] - tcp, p[:, 8:11] - tcp, p[:, 4:5]], axis=1)
    else:
        raise ValueError(f"task {task!r} has no pretraining labels; accepted: {', '.join(LABELS)}")
    return out.astype(np.float32)


def collect(
    task: str, camera_px: int, frames: int, seed: int, oracle_share: float, threads: int
) -> tuple[np.ndarray, np.ndarray]:
    """``frames`` labelled frames of the training split (step 1 of the module's text):
    uint8 ``(N, 3, S, S)`` and float32 labels ``(N, L)``."""
    envs = spp_bench.VectorEnv(
        task,
        regime="episodic",
        obs_mode="rgb",
        options={"camera_px": camera_px},
        threads=threads,
    )
    cameras = [c for c, s in envs.single_observation_space.spaces.items() if s.dtype == np.uint8]
    rng = np.random.default_rng(seed)
    images: list[np.ndarray] = []
    labels: list[np.ndarray] = []
    obs, _ = envs.reset(seed=seed)
    while sum(len(x) for x in images) < frames:
        y = targets(task, obs, envs.privileged_states())
        for c in cameras:
            images.append(np.ascontiguousarray(obs[c].transpose(0, 3, 1, 2)))
            labels.append(y)
        oracle = envs.oracle_actions()
        random = _random_actions(envs, rng)
        use = rng.random(envs.num_envs) < oracle_share
        use = use.reshape((-1,) + (1,) * (oracle.ndim - 1))
        obs, *_ = envs.step(np.where(use, oracle, random))
    envs.close()
    return np.concatenate(images)[:frames], np.concatenate(labels)[:frames]


def _random_actions(envs: spp_bench.VectorEnv, rng: np.random.Generator) -> np.ndarray:
    space = envs.single_action_space
    if hasattr(space, "n"):
        return rng.integers(0, int(space.n), size=envs.num_envs)
    nvec = np.asarray(space.nvec)
    return rng.integers(0, nvec, size=(envs.num_envs, len(nvec)))


def augment(
    x: torch.Tensor, shift: int, jitter: float, gen: torch.Generator, shuffle: bool = False
) -> torch.Tensor:
    """Random shift by up to ``shift`` pixels (edge-padded) and a photometric jitter:
    brightness, contrast and per-channel gains in ``1 +/- jitter``, on floats in [0, 1]. With
    ``shuffle``, each frame's colour channels are also permuted at random (one of six orders),
    so no surface's hue can be a feature."""
    n, _, h, w = x.shape
    if shuffle:
        orders = torch.tensor([[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]])
        pick = orders[torch.randint(0, 6, (n,), generator=gen)]
        x = torch.gather(x, 1, pick[:, :, None, None].expand(n, 3, h, w))
    if shift > 0:
        x = torch_nets.random_shift([x], shift, gen)[0]
    if jitter > 0:
        u = lambda *shape: 1.0 + jitter * (2 * torch.rand(*shape, generator=gen) - 1)  # noqa: E731
        mean = x.mean(dim=(1, 2, 3), keepdim=True)
        x = (x - mean) * u(n, 1, 1, 1) + mean  # contrast
        x = x * u(n, 1, 1, 1) * u(n, 3, 1, 1)  # brightness, channel gains (light colour)
    return x.clamp(0.0, 1.0)


def fit(
    images: np.ndarray,
    labels: np.ndarray,
    epochs: int,
    batch: int,
    lr: float,
    shift: int,
    jitter: float,
    seed: int,
    log: bool = True,
    shuffle: bool = False,
) -> tuple[torch_nets.SmallTrunk, nn.Linear, np.ndarray, np.ndarray]:
    """Trains the trunk and a linear head on standardised labels (step 2): the trunk, the
    head, and the labels' mean and std."""
    torch.manual_seed(seed)
    gen = torch.Generator().manual_seed(seed)
    side = images.shape[-1]
    trunk = torch_nets.SmallTrunk()
    with torch.no_grad():
        flat = trunk(torch.zeros(1, 3, side, side)).shape[1]
    head = nn.Linear(flat, labels.shape[1])
    mean, std = labels.mean(axis=0), labels.std(axis=0) + 1e-3
    y_all = torch.from_numpy((labels - mean) / std)
    x_all = torch.from_numpy(images)
    params = list(trunk.parameters()) + list(head.parameters())
    opt = torch.optim.Adam(params, lr=lr)
    n = len(images)
    steps = epochs * ((n + batch - 1) // batch)
    sched = torch.optim.lr_scheduler.LambdaLR(opt, lambda i: 1.0 - i / max(steps, 1))
    for epoch in range(epochs):
        perm = torch.randperm(n, generator=gen)
        total = 0.0
        for i in range(0, n, batch):
            j = perm[i : i + batch]
            x = augment(x_all[j].float().div_(255.0), shift, jitter, gen, shuffle)
            loss = F.mse_loss(head(trunk(x)), y_all[j])
            opt.zero_grad()
            loss.backward()
            opt.step()
            sched.step()
            total += float(loss.detach()) * len(j)
        if log:
            print(f"epoch {epoch + 1}/{epochs}: loss {total / n:.4f}", flush=True)
    return trunk, head, mean, std


@torch.no_grad()
def r_squared(
    trunk: nn.Module,
    head: nn.Module,
    mean: np.ndarray,
    std: np.ndarray,
    images: np.ndarray,
    labels: np.ndarray,
) -> np.ndarray:
    """R^2 of the fit per label on ``images`` (no augmentation)."""
    preds = []
    for i in range(0, len(images), 512):
        x = torch.from_numpy(images[i : i + 512]).float().div_(255.0)
        preds.append(head(trunk(x)).numpy() * std + mean)
    pred = np.concatenate(preds)
    resid = ((pred - labels) ** 2).sum(axis=0)
    spread = ((labels - labels.mean(axis=0)) ** 2).sum(axis=0) + 1e-12
    return 1.0 - resid / spread


def build_parser() -> argparse.ArgumentParser:
    """The command line."""
    p = argparse.ArgumentParser(description="Pretrain the frozen encoder of the visual track")
    p.add_argument("--task", default="spp", choices=sorted(LABELS))
    p.add_argument("--camera-px", type=int, default=64, help="camera side the frames render at")
    p.add_argument("--frames", type=int, default=96_000, help="training frames (all cameras)")
    p.add_argument("--heldout", type=int, default=2_000, help="held-out frames (another seed)")
    p.add_argument("--oracle-share", type=float, default=0.7)
    p.add_argument("--epochs", type=int, default=10)
    p.add_argument("--batch", type=int, default=128)
    p.add_argument("--lr", type=float, default=1e-3)
    p.add_argument("--shift", type=int, default=4)
    p.add_argument("--jitter", type=float, default=0.3)
    p.add_argument(
        "--channel-shuffle",
        action="store_true",
        help="also permute each frame's colour channels at random (off for the committed ones)",
    )
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--out", required=True, help="the bundle to write (.pt)")
    return p


def check_args(a: argparse.Namespace) -> None:
    """Refuses bad settings before any frame is rendered, naming the accepted values."""
    if not 0.0 <= a.oracle_share <= 1.0:
        raise SystemExit(f"--oracle-share {a.oracle_share}; accepted: 0..=1")
    if not 0.0 <= a.jitter < 1.0:
        raise SystemExit(f"--jitter {a.jitter}; accepted: 0 <= jitter < 1")
    for name in ("frames", "epochs", "batch", "threads"):
        if getattr(a, name) < 1:
            raise SystemExit(f"--{name} {getattr(a, name)}; accepted: a positive integer")
    low = torch_nets.PRETRAINED_MIN_SIDE
    if not low <= a.camera_px <= 512:
        raise SystemExit(f"--camera-px {a.camera_px}; accepted: {low}..=512 (the trunk's convs)")
    if not 0 <= a.shift <= a.camera_px // 4:
        raise SystemExit(f"--shift {a.shift}; accepted: 0..={a.camera_px // 4}")
    out = Path(a.out)
    if out.exists() and out.is_dir():
        raise SystemExit(f"--out {out} is a folder; accepted: a file path (.pt)")
    if not out.parent.exists():
        raise SystemExit(f"--out {out}: its folder {out.parent} does not exist")


def main(argv: list[str] | None = None) -> None:
    """Collects, trains and writes the bundle; prints the held-out fit."""
    a = build_parser().parse_args(argv)
    check_args(a)
    torch.set_num_threads(a.threads)
    torch.use_deterministic_algorithms(True)
    start = time.time()
    images, labels = collect(a.task, a.camera_px, a.frames, a.seed, a.oracle_share, a.threads)
    held_images, held_labels = collect(
        a.task, a.camera_px, a.heldout, a.seed + 10_000, a.oracle_share, a.threads
    )
    collected = time.time() - start
    print(f"collected {len(images):,} + {len(held_images):,} frames in {collected:.0f} s")
    trunk, head, mean, std = fit(
        images,
        labels,
        a.epochs,
        a.batch,
        a.lr,
        a.shift,
        a.jitter,
        a.seed,
        shuffle=a.channel_shuffle,
    )
    r2 = r_squared(trunk, head, mean, std, held_images, held_labels)
    fit_r2 = r_squared(trunk, head, mean, std, images[: a.heldout], labels[: a.heldout])
    names = LABELS[a.task]
    print("held-out R^2: " + ", ".join(f"{n} {v:.3f}" for n, v in zip(names, r2, strict=True)))
    meta = {
        "task": a.task,
        "image_size": a.camera_px,
        "encoder": "pretrained",
        "labels": names,
        "heldout_r2": [round(float(v), 4) for v in r2],
        "train_r2": [round(float(v), 4) for v in fit_r2],
        # `channel_shuffle` only where it is on: the committed bundles predate the flag and
        # their command regenerates them byte for byte.
        "settings": {
            k: v for k, v in vars(a).items() if k != "out" and (k != "channel_shuffle" or v)
        },
        "torch": str(torch.__version__),
    }
    torch_nets.save_bundle(a.out, trunk, meta)
    took = time.time() - start
    print(f"wrote {a.out} ({Path(a.out).stat().st_size:,} bytes) in {took:.0f} s")
    print(json.dumps({k: meta[k] for k in ("heldout_r2", "train_r2")}))


if __name__ == "__main__":
    main()
