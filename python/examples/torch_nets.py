"""The networks of ``ppo_torch.py``: image encoders, the observation encoder that fuses the
cameras with ``proprio``, ``goal``, ``goal_kind`` and the prompt, and the loader of frozen
pretrained weights.

Encoders (``--encoder``):

- ``nature``: the Nature-DQN CNN (32 8x8/4, 64 4x4/2, 64 3x3/1, a 512 linear), the
  reference's Sawyer-Peg visual encoder (``layer_channels [32, 64, 32]``, same kernels and
  strides) up to its last width.
- ``impala``: the IMPALA ResNet (three stacks of 16, 32, 32 channels, each a 3x3 conv, a 3x3/2
  max pool and two residual blocks; a 256 linear).
- ``pretrained``: the reference's Sawyer-Peg CNN (32 8x8/4, 64 4x4/2, 32 3x3/1: a 32 x 4 x 4
  map at 64 px), frozen, pretrained on the task's training split by
  ``pretrain_encoder.py`` (regressing what the simulator knows the frame shows), and a
  trainable 256 ReLU linear over its flattened map: the CPU visual track's encoder. It needs
  ``--encoder-weights`` (a file ``pretrain_encoder.py`` wrote, for the same task and size).
- ``clip-rn50``: CLIP's ResNet-50 image trunk (the ``ModifiedResNet`` of the ``clip``
  package: a 3-conv stem, anti-aliased strided bottlenecks), frozen, read at its last feature
  map (2048 x 7 x 7 at 224 px) and compressed by a trainable 1x1 conv stack (2048 -> 128 ->
  32), as AllenAct's CLIP ResNet baselines: the paper's SPP encoder. It needs
  ``--encoder-weights`` (the trunk is useless untrained).

``--encoder-weights PATH`` loads a state dict (``torch.save(module.state_dict(), PATH)``),
or an encoder bundle (:func:`save_bundle`: the state dict with the task and camera size it
was trained for), into the image encoder's pretrained part and freezes it; a dict whose keys
or shapes do not match, or a bundle of another task or size, is refused naming the first
difference (:func:`load_frozen`). A frozen part's output is computed once per frame and
cached in the rollout (:meth:`ObsEncoder.features`): updates train only what follows it.
"""

from __future__ import annotations

from collections import OrderedDict
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F
from encoder_weights import (  # noqa: F401  (re-exported: the weights files' API)
    BUNDLE_FORMAT,
    load_frozen,
    read_bundle_meta,
    save_bundle,
)
from torch import nn

#: The image encoders ``--encoder`` accepts.
ENCODERS = ("nature", "impala", "pretrained", "clip-rn50")
#: Encoders that are useless without pretrained weights (``--encoder-weights``).
NEEDS_WEIGHTS = ("pretrained", "clip-rn50")
#: The smallest image side the pretrained encoder's trunk reads (its three convs need it).
PRETRAINED_MIN_SIDE = 36
#: Hash buckets of the prompt's words (the Rust PPO's ``prompt_vocab``).
PROMPT_VOCAB = 256
#: Width of the prompt's word embedding (the Rust PPO's ``prompt_dim``).
PROMPT_DIM = 16
#: Words of a prompt the embedding reads (the Rust PPO's ``PROMPT_TOKENS``).
PROMPT_WORDS = 12


def dqn_convs(last: int) -> nn.Sequential:
    """The Nature-DQN conv stack (32 8x8/4, 64 4x4/2, ``last`` 3x3/1, ReLU after each),
    flattened: ``last`` = 64 is Nature's, 32 the reference's Sawyer-Peg CNN."""
    return nn.Sequential(
        nn.Conv2d(3, 32, 8, stride=4),
        nn.ReLU(),
        nn.Conv2d(32, 64, 4, stride=2),
        nn.ReLU(),
        nn.Conv2d(64, last, 3, stride=1),
        nn.ReLU(),
        nn.Flatten(),
    )


class NatureCnn(nn.Module):
    """The Nature-DQN encoder: three ReLU convs and a 512-wide ReLU linear."""

    def __init__(self, side: int) -> None:
        super().__init__()
        self.convs = dqn_convs(64)
        with torch.no_grad():
            flat = self.convs(torch.zeros(1, 3, side, side)).shape[1]
        self.out = nn.Sequential(nn.Linear(flat, 512), nn.ReLU())
        self.dim = 512

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.out(self.convs(x))


class _Residual(nn.Module):
    def __init__(self, channels: int) -> None:
        super().__init__()
        self.conv0 = nn.Conv2d(channels, channels, 3, padding=1)
        self.conv1 = nn.Conv2d(channels, channels, 3, padding=1)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return x + self.conv1(F.relu(self.conv0(F.relu(x))))


class ImpalaCnn(nn.Module):
    """The IMPALA ResNet encoder (Espeholt et al. 2018): stacks of 16, 32, 32 channels."""

    def __init__(self, side: int, channels: tuple[int, ...] = (16, 32, 32)) -> None:
        super().__init__()
        layers: list[nn.Module] = []
        previous = 3
        for c in channels:
            layers += [
                nn.Conv2d(previous, c, 3, padding=1),
                nn.MaxPool2d(3, stride=2, padding=1),
                _Residual(c),
                _Residual(c),
            ]
            previous = c
        layers += [nn.ReLU(), nn.Flatten()]
        self.convs = nn.Sequential(*layers)
        with torch.no_grad():
            flat = self.convs(torch.zeros(1, 3, side, side)).shape[1]
        self.out = nn.Sequential(nn.Linear(flat, 256), nn.ReLU())
        self.dim = 256

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.out(self.convs(x))


class SmallTrunk(nn.Module):
    """The pretrained encoder's frozen part: the reference's Sawyer-Peg visual CNN
    (``layer_channels [32, 64, 32]``, kernels 8, 4, 3, strides 4, 2, 1, ReLU), flattened:
    32 x 4 x 4 = 512 features at 64 px (2.9 M multiply-adds a frame), 32 x 7 x 7 at 84."""

    def __init__(self) -> None:
        super().__init__()
        self.convs = dqn_convs(32)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.convs(x)


class PretrainedCnn(nn.Module):
    """:class:`SmallTrunk` (frozen once weights are loaded) and a trainable compressor, a
    256-wide ReLU linear over the flattened map."""

    def __init__(self, side: int) -> None:
        super().__init__()
        self.trunk = SmallTrunk()
        with torch.no_grad():
            flat = self.trunk(torch.zeros(1, 3, side, side)).shape[1]
        self.compress = nn.Sequential(nn.Linear(flat, 256), nn.ReLU())
        self.dim = 256

    def frozen_part(self) -> nn.Module:
        """The part pretrained weights go into (the trunk)."""
        return self.trunk

    def head(self, features: torch.Tensor) -> torch.Tensor:
        """The trainable part, on the frozen part's output."""
        return self.compress(features)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.head(self.trunk(x))


class _Bottleneck(nn.Module):
    """CLIP's bottleneck: stride-1 convs, an average pool after the 3x3 where it strides."""

    expansion = 4

    def __init__(self, inplanes: int, planes: int, stride: int = 1) -> None:
        super().__init__()
        self.conv1 = nn.Conv2d(inplanes, planes, 1, bias=False)
        self.bn1 = nn.BatchNorm2d(planes)
        self.conv2 = nn.Conv2d(planes, planes, 3, padding=1, bias=False)
        self.bn2 = nn.BatchNorm2d(planes)
        self.avgpool = nn.AvgPool2d(stride) if stride > 1 else nn.Identity()
        self.conv3 = nn.Conv2d(planes, planes * self.expansion, 1, bias=False)
        self.bn3 = nn.BatchNorm2d(planes * self.expansion)
        self.downsample: nn.Module | None = None
        if stride > 1 or inplanes != planes * self.expansion:
            self.downsample = nn.Sequential(
                OrderedDict(
                    [
                        ("-1", nn.AvgPool2d(stride)),
                        ("0", nn.Conv2d(inplanes, planes * self.expansion, 1, bias=False)),
                        ("1", nn.BatchNorm2d(planes * self.expansion)),
                    ]
                )
            )

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        out = F.relu(self.bn1(self.conv1(x)))
        out = self.avgpool(F.relu(self.bn2(self.conv2(out))))
        out = self.bn3(self.conv3(out))
        identity = x if self.downsample is None else self.downsample(x)
        return F.relu(out + identity)


class ClipResNetTrunk(nn.Module):
    """CLIP's ``ModifiedResNet`` up to its last feature map (no attention pool), with the
    parameter names of ``clip.load("RN50")[0].visual`` so its state dict loads as it is
    (``attnpool.*`` keys are dropped by :func:`clip_trunk_state`). RN50: ``layers=(3, 4, 6,
    3)``, ``width=64``."""

    def __init__(self, layers: tuple[int, ...] = (3, 4, 6, 3), width: int = 64) -> None:
        super().__init__()
        self.conv1 = nn.Conv2d(3, width // 2, 3, stride=2, padding=1, bias=False)
        self.bn1 = nn.BatchNorm2d(width // 2)
        self.conv2 = nn.Conv2d(width // 2, width // 2, 3, padding=1, bias=False)
        self.bn2 = nn.BatchNorm2d(width // 2)
        self.conv3 = nn.Conv2d(width // 2, width, 3, padding=1, bias=False)
        self.bn3 = nn.BatchNorm2d(width)
        self.avgpool = nn.AvgPool2d(2)
        inplanes = width
        stages = []
        for i, blocks in enumerate(layers):
            planes = width * 2**i
            stage = [_Bottleneck(inplanes, planes, stride=1 if i == 0 else 2)]
            inplanes = planes * _Bottleneck.expansion
            stage += [_Bottleneck(inplanes, planes) for _ in range(1, blocks)]
            stages.append(nn.Sequential(*stage))
        self.layer1, self.layer2, self.layer3, self.layer4 = stages
        self.channels = inplanes
        # CLIP's preprocessing: its image mean and std (RGB, on [0, 1] pixels).
        # Not in the state dict: CLIP's own has no such keys.
        mean, std = [0.48145466, 0.4578275, 0.40821073], [0.26862954, 0.26130258, 0.27577711]
        self.register_buffer("mean", torch.tensor(mean), persistent=False)
        self.register_buffer("std", torch.tensor(std), persistent=False)

    def adapt_state(self, state: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
        """A CLIP state dict as this trunk holds it (:func:`clip_trunk_state`): what
        :func:`encoder_weights.load_frozen` loads."""
        return clip_trunk_state(state)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        x = (x - self.mean[:, None, None]) / self.std[:, None, None]
        x = F.relu(self.bn1(self.conv1(x)))
        x = F.relu(self.bn2(self.conv2(x)))
        x = self.avgpool(F.relu(self.bn3(self.conv3(x))))
        return self.layer4(self.layer3(self.layer2(self.layer1(x))))


class ClipEncoder(nn.Module):
    """The frozen CLIP trunk and a trainable compressor (1x1 convs to 128 and 32 channels,
    flattened, a 512 linear), AllenAct's ``ClipResNetEncoder`` + ``ResNetTensorGoalEncoder``."""

    def __init__(self, side: int, layers: tuple[int, ...] = (3, 4, 6, 3), width: int = 64):
        super().__init__()
        self.trunk = ClipResNetTrunk(layers, width)
        self.compress = nn.Sequential(
            nn.Conv2d(self.trunk.channels, 128, 1),
            nn.ReLU(),
            nn.Conv2d(128, 32, 1),
            nn.ReLU(),
            nn.Flatten(),
        )
        with torch.no_grad():
            flat = self.compress(self.trunk(torch.zeros(1, 3, side, side))).shape[1]
        self.out = nn.Sequential(nn.Linear(flat, 512), nn.ReLU())
        self.dim = 512

    def frozen_part(self) -> nn.Module:
        """The part pretrained weights go into (the trunk)."""
        return self.trunk

    def head(self, features: torch.Tensor) -> torch.Tensor:
        """The trainable part (compressor and linear), on the trunk's feature map."""
        return self.out(self.compress(features))

    def train(self, mode: bool = True) -> ClipEncoder:
        """Trains the compressor; the frozen trunk's batch norms stay in eval mode."""
        super().train(mode)
        self.trunk.eval()
        return self

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        with torch.no_grad():
            features = self.trunk(x)
        return self.head(features)


def make_image_encoder(name: str, side: int) -> nn.Module:
    """A fresh encoder ``name`` (one of :data:`ENCODERS`) for ``side`` x ``side`` images."""
    if name == "nature":
        return NatureCnn(side)
    if name == "impala":
        return ImpalaCnn(side)
    if name == "pretrained":
        return PretrainedCnn(side)
    if name == "clip-rn50":
        return ClipEncoder(side)
    raise ValueError(f"unknown encoder {name!r}; accepted: {', '.join(ENCODERS)}")


def clip_trunk_state(state: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
    """A CLIP image model's state dict (``model.visual.state_dict()``, or the whole model's
    with ``visual.`` prefixes) without the attention pool: what :class:`ClipResNetTrunk`
    holds."""
    if any(k.startswith("visual.") for k in state):
        state = {k[len("visual.") :]: v for k, v in state.items() if k.startswith("visual.")}
    return {k: v for k, v in state.items() if not k.startswith("attnpool.")}


def _fnv1a64(word: str) -> int:
    h = 0xCBF29CE484222325
    for b in word.encode():
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


def prompt_tokens(prompts: list[str]) -> np.ndarray:
    """Word buckets of each prompt, ``(len(prompts), PROMPT_WORDS)`` int64, the Rust PPO's
    scheme (``baselines/src/agents/ppo/prompt.rs``): words split at every non-alphanumeric
    character, numbers dropped (the goal vector carries them), lower-cased, FNV-1a 64 hashed
    into ``0..PROMPT_VOCAB``; ``PROMPT_VOCAB`` pads."""
    out = np.full((len(prompts), PROMPT_WORDS), PROMPT_VOCAB, dtype=np.int64)
    for i, prompt in enumerate(prompts):
        cleaned = "".join(c if c.isalnum() else " " for c in prompt)
        words = [w for w in cleaned.split() if not w.isdigit()][:PROMPT_WORDS]
        for j, word in enumerate(words):
            out[i, j] = _fnv1a64(word.lower()) % PROMPT_VOCAB
    return out


def random_shift(
    frames: list[torch.Tensor], pad: int, generator: torch.Generator | None = None
) -> list[torch.Tensor]:
    """DrQ's random shift (the reference's ``random_shift`` augmentation, ``pad: 4``): each
    sample's frames edge-padded by ``pad`` pixels and cropped back at one random offset, the
    same offset for every camera of a sample (its ``shift_together_if_cat``); draws from
    ``generator``, else torch's seeded default one."""
    n, _, h, w = frames[0].shape
    dev = frames[0].device
    dx, dy = (
        torch.randint(0, 2 * pad + 1, (n,), device=dev, generator=generator) for _ in range(2)
    )
    rows = torch.arange(h, device=frames[0].device)[None, :] + dy[:, None]
    cols = torch.arange(w, device=frames[0].device)[None, :] + dx[:, None]
    out = []
    for x in frames:
        padded = F.pad(x, (pad, pad, pad, pad), mode="replicate")
        gathered = padded[torch.arange(n)[:, None, None], :, rows[:, :, None], cols[:, None, :]]
        out.append(gathered.permute(0, 3, 1, 2))
    return out


def resize_frames(pixels: torch.Tensor, side: int) -> torch.Tensor:
    """Camera frames as the env gives them (uint8 ``(N, H, W, 3)``, on the device) to uint8
    ``(N, 3, side, side)``, area-averaged where the camera has another size: done once per
    step, so a rollout holds small frames and the update does not resize them again."""
    x = pixels.permute(0, 3, 1, 2)
    if x.shape[-1] == side and x.shape[-2] == side:
        return x.contiguous()
    small = F.interpolate(x.float(), size=(side, side), mode="area")
    return small.round_().clamp_(0, 255).to(torch.uint8)


class ObsEncoder(nn.Module):
    """Every camera through one image encoder each (uint8 frames from
    :func:`resize_frames`, normalised on the device), concatenated with ``proprio``, ``goal``,
    the one-hot ``goal_kind``, the state vector where there is one, and the mean word
    embedding of the prompt. With ``shift`` > 0, training passes (``module.train()``)
    randomly shift the frames by up to that many pixels (:func:`random_shift`)."""

    def __init__(
        self,
        cameras: list[str],
        vector_dim: int,
        encoder: str,
        image_size: int,
        use_prompt: bool,
        shift: int = 0,
    ) -> None:
        super().__init__()
        self.cameras = cameras
        self.image_size = image_size
        self.images = nn.ModuleDict({c: make_image_encoder(encoder, image_size) for c in cameras})
        self.prompt = nn.EmbeddingBag(
            PROMPT_VOCAB + 1, PROMPT_DIM, mode="mean", padding_idx=PROMPT_VOCAB
        )
        self.use_prompt = use_prompt
        self.shift = shift
        #: Cameras whose encoder has a frozen pretrained part: their frames enter as that
        #: part's output (:meth:`features`), computed once per frame.
        self.cached: set[str] = set()
        self.dim = (
            sum(e.dim for e in self.images.values())
            + vector_dim
            + (PROMPT_DIM if use_prompt else 0)
        )

    def freeze(self, path: str | Path, expect: dict[str, object] | None = None) -> None:
        """Loads the pretrained weights at ``path`` into every camera's encoder
        (:func:`load_frozen`) and caches their frozen part's output from then on."""
        for camera, encoder in self.images.items():
            load_frozen(encoder, path, expect)
            self.cached.add(camera)

    @torch.no_grad()
    def features(self, x: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
        """``x`` with each cached camera's frames replaced by its frozen part's output (float
        ``(N, D)``): what the rollout keeps, so updates never run the frozen part again."""
        out = dict(x)
        for camera in self.cached:
            encoder = self.images[camera]
            trunk = encoder.frozen_part() if hasattr(encoder, "frozen_part") else encoder
            out[camera] = trunk(self.frame(x[camera]))
        return out

    def frame(self, pixels: torch.Tensor) -> torch.Tensor:
        """A batch of frames as :func:`resize_frames` keeps them (uint8 ``(N, 3, S, S)``) to
        floats in [0, 1]."""
        return pixels.float().div_(255.0)

    def forward(
        self,
        pixels: dict[str, torch.Tensor],
        vector: torch.Tensor,
        tokens: torch.Tensor | None,
    ) -> torch.Tensor:
        live = [c for c in self.cameras if c not in self.cached]
        frames = [self.frame(pixels[c]) for c in live]
        if self.training and self.shift > 0 and frames:
            frames = random_shift(frames, self.shift)
        encoded = {c: self.images[c](f) for c, f in zip(live, frames, strict=True)}
        for c in self.cached:
            encoder = self.images[c]
            encoded[c] = encoder.head(pixels[c]) if hasattr(encoder, "head") else pixels[c]
        parts = [encoded[c] for c in self.cameras]
        parts.append(vector)
        if self.use_prompt:
            assert tokens is not None
            parts.append(self.prompt(tokens))
        return torch.cat(parts, dim=-1)
