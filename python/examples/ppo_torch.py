"""Single-file PPO in PyTorch on spp_bench (CleanRL's style), writing an spp-bench run folder,
on the state vector or on the cameras.

    pip install './python[torch]'
    python python/examples/ppo_torch.py --regime ours-std --train-steps 500000 --out runs
    python python/examples/ppo_torch.py --task sawyer-peg --obs-mode rgb --encoder impala

Vector env in lockstep (K = the task's protocol value), GAE, clipped surrogate and value
losses, normalised advantages, a linearly decaying learning rate. Envs run in ``SAME_STEP``
mode so a truncated phase bootstraps from its final observation (``info["final_obs"]``).
The run folder is the CLI's format: ``spp-bench report runs/<id>`` and ``spp-bench submit``
read it. Its checkpoints hold the agent too (weights, Adam, the rollout so far, torch's RNG):
a killed run given the same ``--run-id`` again continues where it stopped, and with
``--deterministic`` on a CPU writes the records of a run never killed.

State mode: two tanh MLPs (actor, critic) over ``proprio``, ``goal``, the state vector and the
one-hot goal kind, the Rust PPO's input. Rgb mode (``--obs-mode rgb``): every camera of the
task through its own image encoder (``torch_nets.py``: ``--encoder nature|impala|clip-rn50``,
``--image-size``, ``--encoder-weights`` for a frozen pretrained one), fused with ``proprio``,
``goal``, the goal kind and the prompt's word embedding, one shared trunk for both heads (the
reference's ``shared_state_encoder``). Frames go to torch without a copy
(``torch.from_numpy``) and are normalised on the device; ``--device cuda`` adds bfloat16
autocast (``--amp``) and ``--compile`` compiles the network.

Hyper-parameters default to the task's protocol (its spec's ``defaults.learner``: the Rust
PPO's), and in rgb mode to the reference's visual configs where they say otherwise
(`ppo_settings.VISUAL`).

``train(trial)`` is also a sweep trainer: ``agent = "python:python/examples/ppo_torch.py:train"``
in a grid (``examples/sweeps/spp_torch.toml``); hyper-parameters are ``agent_options``.
"""

from __future__ import annotations

import argparse
import contextlib
import hashlib
import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn
from torch.distributions import Categorical

sys.path.insert(0, str(Path(__file__).resolve().parent))
import torch_nets  # noqa: E402  (the sibling files, also when a sweep loads this one by path)
from ppo_settings import (  # noqa: E402
    SETTINGS,
    build_parser,
    hyper_parameters,
    pick_device,
    split_steps,
)

import spp_bench  # noqa: E402
from spp_bench.sweep import Point, Trial  # noqa: E402

GYM_IDS = {task: gym_id for gym_id, task in spp_bench.env_ids().items()}
"""Task name -> Gymnasium id, for every registered task (its current version)."""


class Observations:
    """A batch of observations on the device: camera frames (uint8 ``(N, 3, S, S)`` at the
    encoder's side ``S``, ``torch_nets.resize_frames``; a frozen encoder's output instead
    once ``net`` is set), the vector part (``proprio``, ``goal``, ``state``, one-hot goal
    kind) and the prompt's word buckets."""

    def __init__(self, cameras: list[str], device: torch.device, side: int) -> None:
        self.cameras, self.device, self.side = cameras, device, side
        #: The network whose frozen encoders' outputs replace their cameras' frames (set once
        #: weights are loaded); None: frames as they are.
        self.net: ActorCritic | None = None

    def vector(self, obs: dict[str, np.ndarray]) -> torch.Tensor:
        kind = np.eye(3, dtype=np.float32)[obs["goal_kind"]]
        parts = [obs["proprio"], obs["goal"], kind] + ([obs["state"]] if "state" in obs else [])
        return torch.from_numpy(np.concatenate(parts, axis=1)).to(self.device)

    def __call__(self, obs: dict[str, np.ndarray], prompts: list[str]) -> dict[str, torch.Tensor]:
        out: dict[str, torch.Tensor] = {
            c: torch_nets.resize_frames(
                torch.from_numpy(obs[c]).to(self.device, non_blocking=True), self.side
            )
            for c in self.cameras
        }
        out["vector"] = self.vector(obs)
        out["tokens"] = torch.from_numpy(torch_nets.prompt_tokens(prompts)).to(self.device)
        return out if self.net is None else self.net.encoder.features(out)


class ActorCritic(nn.Module):
    """State mode: two tanh MLPs (hidden-hidden), one per head. Rgb mode: the camera encoders
    and the vector part fused (``torch_nets.ObsEncoder``), a shared ReLU trunk of 512, a
    linear per head. A categorical head per action dimension."""

    def __init__(
        self, cameras: list[str], vector_dim: int, nvec: list[int], hp: argparse.Namespace
    ) -> None:
        super().__init__()
        self.nvec = nvec
        self.visual = bool(cameras)
        if self.visual:
            self.encoder = torch_nets.ObsEncoder(
                cameras, vector_dim, hp.encoder, hp.image_size, use_prompt=True, shift=hp.shift
            )
            self.trunk = nn.Sequential(nn.Linear(self.encoder.dim, 512), nn.ReLU())
            self.actor = _linear(512, sum(nvec), 0.01)
            self.critic = _linear(512, 1, 1.0)
        else:
            self.actor = _mlp(vector_dim, hp.hidden, sum(nvec), 0.01)
            self.critic = _mlp(vector_dim, hp.hidden, 1, 1.0)

    def forward(self, x: dict[str, torch.Tensor]) -> tuple[torch.Tensor, torch.Tensor]:
        """Logits (all action dimensions side by side) and values; a camera whose encoder is
        frozen enters as its cached features (``Observations`` computes them)."""
        if self.visual:
            h = self.trunk(self.encoder(x, x["vector"], x["tokens"]))
            return self.actor(h), self.critic(h).squeeze(-1)
        v = x["vector"]
        return self.actor(v), self.critic(v).squeeze(-1)

    def dists(self, logits: torch.Tensor) -> list[Categorical]:
        return [Categorical(logits=lg) for lg in torch.split(logits.float(), self.nvec, dim=-1)]


def _linear(inputs: int, out: int, std: float) -> nn.Linear:
    layer = nn.Linear(inputs, out)
    nn.init.orthogonal_(layer.weight, std)
    nn.init.zeros_(layer.bias)
    return layer


def _mlp(inputs: int, hidden: int, out: int, std: float) -> nn.Sequential:
    return nn.Sequential(
        _linear(inputs, hidden, np.sqrt(2)),
        nn.Tanh(),
        _linear(hidden, hidden, np.sqrt(2)),
        nn.Tanh(),
        _linear(hidden, out, std),
    )


@dataclass
class Rollout:
    """One rollout's buffers, ``(T, K, ...)`` on the device: observations (as
    :class:`Observations` gives them), actions, their log-probabilities, rewards (truncated
    phases already bootstrapped), phase ends and values."""

    obs: dict[str, torch.Tensor]
    actions: torch.Tensor
    logp: torch.Tensor
    rewards: torch.Tensor
    dones: torch.Tensor
    values: torch.Tensor


class Timer:
    """Seconds per part of the loop (``env``: the Rust step, render included; ``encode``:
    frames to the device, resized, and through a frozen encoder (once per frame); ``act``:
    the rollout's forward passes and sampling; ``forward`` and ``backward``: the PPO epochs'
    forward passes with the losses, and their backward passes with the optimiser steps (GAE
    counts as forward); ``eval``: checkpoint evaluations)."""

    def __init__(self, device: torch.device) -> None:
        self.device = device
        self.seconds: dict[str, float] = dict.fromkeys(
            ["env", "encode", "act", "forward", "backward", "eval"], 0.0
        )

    @contextlib.contextmanager
    def part(self, name: str):  # type: ignore[no-untyped-def]
        start = time.perf_counter()
        yield
        if self.device.type == "cuda":
            torch.cuda.synchronize()
        self.seconds[name] += time.perf_counter() - start


def train(trial: Trial, timer: Timer | None = None) -> None:
    """Trains PPO on ``trial``'s grid point until its run is done (the sweep-trainer protocol
    of ``spp_bench.sweep.Trial``)."""
    envs = trial.make_envs(autoreset_mode="same-step")
    point = trial.point
    hp = hyper_parameters(trial.agent_options, point.task, envs.task_info.spec, point.obs_mode)
    device = pick_device(hp.device)
    torch.manual_seed(trial.seed)
    if device.type == "cpu":
        torch.set_num_threads(max(1, point.threads or 1))
    if hp.deterministic:
        torch.use_deterministic_algorithms(True)
    amp = device.type == "cuda" and hp.amp != "off"
    autocast = (
        (lambda: torch.autocast("cuda", dtype=torch.bfloat16)) if amp else contextlib.nullcontext
    )
    timer = timer or Timer(device)
    k = envs.num_envs
    space = envs.single_action_space
    nvec = [int(space.n)] if hasattr(space, "n") else [int(n) for n in space.nvec]
    obs_space = envs.single_observation_space
    cameras = [name for name, s in obs_space.spaces.items() if s.dtype == np.uint8]
    to_device = Observations(cameras, device, hp.image_size)
    vector_dim = 3 + sum(
        obs_space[key].shape[0] for key in ("proprio", "goal", "state") if key in obs_space.spaces
    )
    # The network (and any weights file) before the run folder: a bad file leaves no run.
    net = ActorCritic(cameras, vector_dim, nvec, hp).to(device)
    if hp.encoder_weights:
        if not cameras:
            raise ValueError(
                "encoder_weights: state mode has no image encoder (use --obs-mode rgb)"
            )
        expect = {"task": point.task, "image_size": hp.image_size, "encoder": hp.encoder}
        net.encoder.freeze(hp.encoder_weights, expect)
        to_device.net = net
        # The weights are part of the configuration: their digest goes into run.json.
        digest = hashlib.sha256(Path(hp.encoder_weights).read_bytes()).hexdigest()
        hp.encoder_sha256 = digest
    params = [p for p in net.parameters() if p.requires_grad]
    opt = torch.optim.Adam(params, lr=hp.lr, eps=1e-5)
    # The agent's part of each checkpoint: weights, Adam, torch's RNG, and the rollout so far
    # (a checkpoint falls mid-rollout): a killed run continues where it stopped, same bytes.
    at = {"t": 0}  # the rollout step the loop is at
    saved: dict[str, Any] = {}
    save, load = spp_bench.checkpoint.torch_io(
        {"net": net, "opt": opt},
        extra=lambda: {"t": at["t"], "roll": vars(roll)},
        restore_extra=saved.update,
    )
    run = trial.make_run(envs, "ppo-torch", agent_params=vars(hp), save=save, load=load)
    obs, info = run.reset(seed=trial.seed)
    prompts = list(info["prompt"])
    x = to_device(obs, prompts)
    model = torch.compile(net) if hp.compile else net

    @torch.no_grad()
    def policy(
        o: dict[str, np.ndarray], seeds: np.ndarray, first: np.ndarray, texts: list[str]
    ) -> np.ndarray:
        with autocast():
            logits, _ = model(to_device(o, list(texts)))
        probs = [d.probs.cpu() for d in net.dists(logits)]
        out = []
        for i, s in enumerate(seeds):
            g = torch.Generator().manual_seed(int(s) % 2**63)
            out.append([int(torch.multinomial(p[i], 1, generator=g)) for p in probs])
        arr = np.asarray(out, dtype=np.int64)
        return arr[:, 0] if len(nvec) == 1 else arr

    T = hp.rollout
    roll = Rollout(
        obs={key: torch.zeros((T, *v.shape), dtype=v.dtype, device=device) for key, v in x.items()},
        actions=torch.zeros((T, k, len(nvec)), dtype=torch.long, device=device),
        logp=torch.zeros((T, k), device=device),
        rewards=torch.zeros((T, k), device=device),
        dones=torch.zeros((T, k), device=device),
        values=torch.zeros((T, k), device=device),
    )
    if saved:  # resumed: the rollout as the checkpoint left it (the lr is in Adam's state)
        at["t"] = int(saved["t"])
        for name, value in saved["roll"].items():
            setattr(roll, name, value.to(device) if torch.is_tensor(value) else value)
        roll.obs = {key: v.to(device) for key, v in roll.obs.items()}
    while not run.done:
        if at["t"] == 0:
            frac = min(run.total_steps / run.train_steps, 1.0)
            for group in opt.param_groups:
                group["lr"] = hp.lr + frac * (hp.lr_final - hp.lr)
        net.eval()
        for t in range(at["t"], T):
            with timer.part("act"), torch.no_grad(), autocast():
                logits, value = model(x)
                ds = net.dists(logits)
                action = torch.stack([d.sample() for d in ds], dim=-1)
                logp = sum(d.log_prob(action[:, i]) for i, d in enumerate(ds))
            act = action.cpu().numpy()
            with timer.part("env"):
                obs, reward, term, trunc, info = envs.step(act[:, 0] if len(nvec) == 1 else act)
            r = torch.as_tensor(reward, dtype=torch.float32, device=device)
            if "_final_obs" in info and trunc.any():
                # Bootstrap truncated phases from their last observation.
                idx = np.flatnonzero(trunc & info["_final_obs"])
                finals = {
                    key: np.stack([info["final_obs"][i][key] for i in idx])
                    for key in info["final_obs"][idx[0]]
                }
                with torch.no_grad(), autocast():
                    _, final_v = model(to_device(finals, [prompts[i] for i in idx]))
                r[idx] += hp.gamma * final_v.float()
            for key, v in x.items():
                roll.obs[key][t] = v
            roll.actions[t], roll.logp[t], roll.values[t], roll.rewards[t] = (
                action,
                logp,
                value.float(),
                r,
            )
            roll.dones[t] = torch.as_tensor(term | trunc, dtype=torch.float32, device=device)
            if "_prompt" in info:
                for i in np.flatnonzero(info["_prompt"]):
                    prompts[i] = info["prompt"][i]
            with timer.part("encode"):
                x = to_device(obs, prompts)
            at["t"] = t + 1
            with timer.part("eval"):
                run.after_step(policy)  # evaluates and checkpoints when due
            if run.done:
                break
        if run.done:
            break  # the rollout was cut by the run's end: no update after the last step
        net.train()
        update(model, net, opt, params, hp, autocast, timer, x, roll)
        at["t"] = 0


def update(
    model: nn.Module,
    net: ActorCritic,
    opt: torch.optim.Optimizer,
    params: list[nn.Parameter],
    hp: argparse.Namespace,
    autocast: Any,
    timer: Timer,
    x: dict[str, torch.Tensor],
    roll: Rollout,
) -> None:
    """One PPO update on a full rollout: GAE, then ``epochs`` x ``minibatches`` steps."""
    buf_r, buf_v, buf_done = roll.rewards, roll.values, roll.dones
    T, k = buf_r.shape
    with timer.part("forward"), torch.no_grad(), autocast():
        next_v = model(x)[1].float()
    with timer.part("forward"), torch.no_grad():
        adv = torch.zeros_like(buf_r)
        last = torch.zeros(k, device=buf_r.device)
        for t in reversed(range(T)):
            nv = next_v if t == T - 1 else buf_v[t + 1]
            nonterminal = 1.0 - buf_done[t]
            delta = buf_r[t] + hp.gamma * nv * nonterminal - buf_v[t]
            last = delta + hp.gamma * hp.gae_lambda * nonterminal * last
            adv[t] = last
        ret = adv + buf_v
    n = T * k
    flat = {key: v.reshape(n, *v.shape[2:]) for key, v in roll.obs.items()}
    ba, blogp = roll.actions.reshape(n, -1), roll.logp.reshape(-1)
    badv, bret, bv = adv.reshape(-1), ret.reshape(-1), buf_v.reshape(-1)
    mb = max(1, n // hp.minibatches)
    for _ in range(hp.epochs):
        perm = torch.randperm(n, device=buf_r.device)
        for i in range(0, n, mb):
            j = perm[i : i + mb]
            with timer.part("forward"):
                loss = ppo_loss(model, net, hp, autocast, flat, j, ba, blogp, badv, bret, bv)
            with timer.part("backward"):
                opt.zero_grad()
                loss.backward()
                nn.utils.clip_grad_norm_(params, hp.max_grad_norm)
                opt.step()


def ppo_loss(
    model: nn.Module,
    net: ActorCritic,
    hp: argparse.Namespace,
    autocast: Any,
    flat: dict[str, torch.Tensor],
    j: torch.Tensor,
    ba: torch.Tensor,
    blogp: torch.Tensor,
    badv: torch.Tensor,
    bret: torch.Tensor,
    bv: torch.Tensor,
) -> torch.Tensor:
    """The clipped surrogate, clipped value loss and entropy bonus on minibatch ``j``."""
    with autocast():
        logits, v = model({key: val[j] for key, val in flat.items()})
    v = v.float()
    ds = net.dists(logits)
    logp = sum(d.log_prob(ba[j, c]) for c, d in enumerate(ds))
    ent = sum(d.entropy() for d in ds)
    ratio = (logp - blogp[j]).exp()
    ad = (badv[j] - badv[j].mean()) / (badv[j].std() + 1e-8)
    pg = torch.max(-ad * ratio, -ad * ratio.clamp(1 - hp.clip, 1 + hp.clip)).mean()
    v_clip = bv[j] + (v - bv[j]).clamp(-hp.clip, hp.clip)
    vl = 0.5 * torch.max((v - bret[j]) ** 2, (v_clip - bret[j]) ** 2).mean()
    return pg + hp.vf_coef * vl - hp.ent_coef * ent.mean()


def main() -> None:
    a = build_parser(sorted(GYM_IDS)).parse_args()
    if a.splits:
        splits = a.splits.split(",")
    else:  # the training split and the first evaluation split
        task = next(t for t in spp_bench.tasks() if t["name"] == a.task)
        splits = [s["name"] for s in task["splits"]][:2]
    options = tuple(
        (name, str(getattr(a, name))) for name in SETTINGS if getattr(a, name) is not None
    )
    mode = "" if a.obs_mode == "state" else f"-{a.obs_mode}"
    point = Point(
        task=a.task,
        splits=tuple(splits),
        agent="python:ppo_torch.py:train",
        regime=a.regime,
        seed=a.seed,
        obs_mode=a.obs_mode,
        train_steps=a.train_steps,
        eval_every=a.eval_every,
        split_eval_every=tuple(sorted(split_steps(s) for s in a.split_eval_every)),
        episodes=a.episodes,
        envs=a.num_envs,
        threads=a.threads,
        options=tuple(tuple(o.split("=", 1)) for o in a.option),
        agent_options=options,
        run_id=a.run_id or f"{a.task}-ppo-torch-{a.regime}{mode}-s{a.seed}-{int(time.time())}",
    )

    def show(m: dict) -> None:
        success = "  ".join(f"{k[8:]} {v:.3f}" for k, v in m.items() if k.startswith("success/"))
        print(f"[{m['env_steps']:>9,}] success {success}, resets {m['resets']}", flush=True)

    trial = Trial(point=point, out=Path(a.out), report=show)
    start = time.time()
    hp_device = pick_device(dict(options).get("device", "auto"))
    timer = Timer(hp_device)
    train(trial, timer)
    run = trial.run
    assert run is not None
    complete = run.close()
    seconds = time.time() - start
    c = run.env.counters
    print(
        f"done in {seconds:.0f} s: {run.total_steps:,} steps ({run.total_steps / seconds:,.0f}/s), "
        f"{c['resets']} resets ({c['resets_by_cause']}), run folder {run.path} "
        f"({'complete' if complete else 'partial'})"
    )
    parts = "  ".join(f"{k} {v:.1f} s" for k, v in timer.seconds.items())
    print(f"time: {parts}")
    if a.timing:
        report = {"seconds": seconds, "steps": run.total_steps, "parts": timer.seconds}
        if hp_device.type == "cuda":
            report["max_memory_bytes"] = torch.cuda.max_memory_allocated()
        Path(a.timing).write_text(json.dumps(report, indent=2) + "\n")


if __name__ == "__main__":
    main()
