"""The settings of ``ppo_torch.py``: the shared defaults, the task protocol's learner values,
the reference's visual-config overrides, their parsing from strings (a sweep's
``agent_options``) and the device choice."""

from __future__ import annotations

import argparse
from typing import Any

import torch
import torch_nets

#: Settings that are the same for every task (the Rust PPO's), and the rgb network's.
COMMON: dict[str, Any] = {
    "hidden": 128,
    "gamma": 0.99,
    "gae_lambda": 0.95,
    "ent_coef": 0.01,
    "vf_coef": 0.5,
    "max_grad_norm": 0.5,
    "encoder": "nature",
    "image_size": 84,
    "encoder_weights": "",
    "shift": 0,
    "device": "auto",
    "amp": "auto",
    "compile": False,
    "deterministic": False,
}
#: Settings the task's protocol gives (``spec["defaults"]["learner"]``), by their names there.
PROTOCOL = {
    "lr": "lr",
    "lr_final": "lr_end",
    "rollout": "rollout",
    "epochs": "epochs",
    "minibatches": "minibatches",
    "clip": "clip",
}
#: The reference's visual configs where they differ from the task's protocol (zcczhang/rmrl:
#: ``projects/sawyer_peg/experiments/cfg/visual.yaml``; SPP's ``rgb.yaml`` matches SPP's
#: protocol: lr 3e-4 to 2e-4, rollout 200, 10 epochs, 4 minibatches, clip 0.1, value 0.5;
#: ``shift``: the random-shift augmentation's padding in pixels, Sawyer-Peg's ``pad: 4``).
VISUAL: dict[str, dict[str, Any]] = {"sawyer-peg": {"lr_final": 3.5e-4, "vf_coef": 0.3, "shift": 4}}
#: Every setting's name.
SETTINGS = tuple(COMMON) + tuple(PROTOCOL)


def _parse(name: str, text: str, like: Any) -> Any:
    if isinstance(like, bool):
        if text.lower() in ("1", "true", "yes", "on"):
            return True
        if text.lower() in ("0", "false", "no", "off"):
            return False
        raise ValueError(f"PPO option {name}={text!r}; accepted: true, false")
    try:
        return type(like)(text)
    except ValueError as e:
        raise ValueError(f"PPO option {name}={text!r}: {e}") from e


def hyper_parameters(
    options: dict[str, str], task: str, spec: dict[str, Any], obs_mode: str
) -> argparse.Namespace:
    """The run's settings: :data:`COMMON`, the task's protocol (``spec``'s learner defaults),
    :data:`VISUAL` in rgb mode, then ``options`` (strings, as a grid's ``agent_options``)."""
    unknown = sorted(set(options) - set(SETTINGS))
    if unknown:
        raise ValueError(f"unknown PPO options {unknown}; accepted: {', '.join(SETTINGS)}")
    learner = spec["defaults"]["learner"]
    values = dict(COMMON)
    values.update({ours: learner[theirs] for ours, theirs in PROTOCOL.items()})
    if obs_mode == "rgb":
        values.update(VISUAL.get(task, {}))
    for key, text in options.items():
        values[key] = _parse(key, text, values[key])
    if values["encoder"] not in torch_nets.ENCODERS:
        raise ValueError(
            f"encoder {values['encoder']!r}; accepted: {', '.join(torch_nets.ENCODERS)}"
        )
    if values["encoder"] in torch_nets.NEEDS_WEIGHTS and not values["encoder_weights"]:
        raise ValueError(
            f"encoder {values['encoder']} is a frozen pretrained trunk: give encoder_weights "
            "(pretrain_encoder.py writes one for the pretrained encoder)"
        )
    if values["encoder"] == "pretrained" and "image_size" not in options:
        # The size the trunk was pretrained at, as its bundle says.
        meta = torch_nets.read_bundle_meta(values["encoder_weights"]) or {}
        values["image_size"] = int(meta.get("image_size", values["image_size"]))
    if not 0 <= values["shift"] <= values["image_size"] // 4:
        raise ValueError(f"shift {values['shift']}; accepted: 0..={values['image_size'] // 4}")
    if not 16 <= values["image_size"] <= 512:
        raise ValueError(f"image_size {values['image_size']}; accepted: 16..=512")
    low = torch_nets.PRETRAINED_MIN_SIDE
    if values["encoder"] == "pretrained" and values["image_size"] < low:
        raise ValueError(
            f"image_size {values['image_size']}: the pretrained encoder reads at least {low} px; "
            f"accepted: {low}..=512"
        )
    if values["device"] not in ("auto", "cpu", "cuda"):
        raise ValueError(f"device {values['device']!r}; accepted: auto, cpu, cuda")
    if values["amp"] not in ("auto", "on", "off"):
        raise ValueError(f"amp {values['amp']!r}; accepted: auto, on, off")
    return argparse.Namespace(**values)


def pick_device(name: str) -> torch.device:
    """``auto``: CUDA where there is a GPU, else the CPU."""
    if name == "auto":
        name = "cuda" if torch.cuda.is_available() else "cpu"
    if name == "cuda" and not torch.cuda.is_available():
        raise ValueError("device cuda: torch sees no CUDA GPU here; accepted: auto, cpu")
    return torch.device(name)


def split_steps(text: str) -> tuple[str, int]:
    """``SPLIT=STEPS`` as a pair (an ``argparse`` error naming the bad value otherwise)."""
    split, _, steps = text.partition("=")
    if not split or not steps.isdigit() or int(steps) == 0:
        raise SystemExit(
            f"--split-eval-every `{text}`; accepted: SPLIT=STEPS, STEPS a positive integer"
        )
    return split, int(steps)


def build_parser(tasks: list[str]) -> argparse.ArgumentParser:
    """The command line of ``ppo_torch.py`` for ``tasks`` (settings left out take the task's
    protocol values)."""
    p = argparse.ArgumentParser(description="PPO (PyTorch) on an spp_bench task")
    p.add_argument("--task", default="spp", choices=tasks)
    p.add_argument("--obs-mode", default="state", choices=["state", "rgb"])
    p.add_argument("--regime", default="ours-std")
    p.add_argument("--splits", default=None, help="comma-separated eval splits")
    p.add_argument("--train-steps", type=int, default=500_000)
    p.add_argument("--eval-every", type=int, default=50_000)
    p.add_argument(
        "--split-eval-every",
        action="append",
        default=[],
        metavar="SPLIT=STEPS",
        help="evaluate SPLIT only every STEPS env steps (a multiple of --eval-every) and at "
        "the end",
    )
    p.add_argument("--episodes", type=int, default=None)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--num-envs", type=int, default=None)
    p.add_argument(
        "--option",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="task option, e.g. budget=2",
    )
    for name in SETTINGS:
        flag = f"--{name.replace('_', '-')}"
        if isinstance(COMMON.get(name), bool):
            p.add_argument(flag, action="store_const", const="true", default=None)
        else:
            p.add_argument(flag, default=None, help=f"(default: {COMMON.get(name, 'protocol')})")
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--out", default="runs")
    p.add_argument("--run-id", default=None)
    p.add_argument("--timing", default=None, help="write the time split as JSON to this file")
    return p
