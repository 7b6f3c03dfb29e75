"""Single-file PPO in PyTorch on spp_bench (CleanRL's style), writing an spp-bench run folder.

    pip install './python[torch]'
    python python/examples/ppo_torch.py --regime ours-std --train-steps 500000 --out runs

Vector env in lockstep (K = the task's protocol value), GAE, clipped surrogate and value
losses, normalised advantages, a linearly decaying learning rate. Envs run in ``SAME_STEP``
mode so a truncated phase bootstraps from its final observation (``info["final_obs"]``).
The run folder is the CLI's format: ``spp-bench report runs/<id>`` and ``spp-bench submit``
read it.

``train(trial)`` is also a sweep trainer: ``agent = "python:python/examples/ppo_torch.py:train"``
in a grid (``examples/sweeps/spp_torch.toml``); hyper-parameters are ``agent_options``.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
import torch
from torch import nn
from torch.distributions import Categorical

import spp_bench
from spp_bench.sweep import Point, Trial

GYM_IDS = {
    "spp": "spp_bench/SPP-v2",
    "sawyer-peg": "spp_bench/SawyerPeg-v3",
    "objectnav": "spp_bench/ObjectNav-v1",
    "line": "spp_bench/Line-v1",
}


def flatten(obs: dict[str, np.ndarray]) -> torch.Tensor:
    """proprio, goal, the task's state vector and the one-hot goal kind side by side (the
    vector the Rust PPO reads in state mode)."""
    kind = np.eye(3, dtype=np.float32)[obs["goal_kind"]]
    parts = [obs["proprio"], obs["goal"], obs["state"], kind]
    return torch.as_tensor(np.concatenate(parts, axis=1))


class ActorCritic(nn.Module):
    """Two tanh MLPs (hidden-hidden), one per head; a categorical head per action dimension."""

    def __init__(self, obs_dim: int, nvec: list[int], hidden: int) -> None:
        super().__init__()
        self.nvec = nvec

        def mlp(out: int, std: float) -> nn.Sequential:
            layers = [
                nn.Linear(obs_dim, hidden),
                nn.Tanh(),
                nn.Linear(hidden, hidden),
                nn.Tanh(),
                nn.Linear(hidden, out),
            ]
            for layer in layers:
                if isinstance(layer, nn.Linear):
                    nn.init.orthogonal_(layer.weight, np.sqrt(2))
                    nn.init.zeros_(layer.bias)
            nn.init.orthogonal_(layers[-1].weight, std)
            return nn.Sequential(*layers)

        self.critic = mlp(1, 1.0)
        self.actor = mlp(sum(nvec), 0.01)

    def value(self, x: torch.Tensor) -> torch.Tensor:
        return self.critic(x).squeeze(-1)

    def dists(self, x: torch.Tensor) -> list[Categorical]:
        return [Categorical(logits=lg) for lg in torch.split(self.actor(x), self.nvec, dim=-1)]

    def act(self, x: torch.Tensor, action: torch.Tensor | None = None):
        ds = self.dists(x)
        if action is None:
            action = torch.stack([d.sample() for d in ds], dim=-1)
        logp = sum(d.log_prob(action[:, i]) for i, d in enumerate(ds))
        entropy = sum(d.entropy() for d in ds)
        return action, logp, entropy, self.value(x)


# The Rust PPO's SPP settings (baselines/src/agents/ppo/config.rs).
DEFAULTS: dict[str, float | int] = {
    "rollout": 200,  # steps per env per update
    "hidden": 128,
    "lr": 3e-4,
    "lr_final": 2e-4,
    "gamma": 0.99,
    "gae_lambda": 0.95,
    "epochs": 10,
    "minibatches": 4,
    "clip": 0.1,
    "ent_coef": 0.01,
    "vf_coef": 0.5,
}


def hyper_parameters(options: dict[str, str]) -> argparse.Namespace:
    """``DEFAULTS`` with ``options`` (strings, as a grid's ``agent_options``) over them."""
    unknown = sorted(set(options) - set(DEFAULTS))
    if unknown:
        raise ValueError(f"unknown PPO options {unknown}; accepted: {', '.join(DEFAULTS)}")
    return argparse.Namespace(
        **{k: type(v)(options[k]) if k in options else v for k, v in DEFAULTS.items()}
    )


def train(trial: Trial) -> None:
    """Trains PPO on ``trial``'s grid point until its run is done (the sweep-trainer protocol
    of ``spp_bench.sweep.Trial``)."""
    hp = hyper_parameters(trial.agent_options)
    torch.manual_seed(trial.seed)
    torch.set_num_threads(1)
    envs = trial.make_envs(autoreset_mode="same-step")
    k = envs.num_envs
    space = envs.single_action_space
    nvec = [int(space.n)] if hasattr(space, "n") else [int(n) for n in space.nvec]
    run = trial.make_run(envs, "ppo-torch", agent_params=vars(hp))
    obs, _ = run.reset(seed=trial.seed)
    x = flatten(obs)
    net = ActorCritic(x.shape[1], nvec, hp.hidden)
    opt = torch.optim.Adam(net.parameters(), lr=hp.lr, eps=1e-5)

    @torch.no_grad()
    def policy(o: dict[str, np.ndarray], seeds: np.ndarray, first: np.ndarray) -> np.ndarray:
        logits = [d.logits for d in net.dists(flatten(o))]
        out = []
        for i, s in enumerate(seeds):
            g = torch.Generator().manual_seed(int(s) % 2**63)
            out.append([int(torch.multinomial(lg[i].softmax(-1), 1, generator=g)) for lg in logits])
        arr = np.asarray(out, dtype=np.int64)
        return arr[:, 0] if len(nvec) == 1 else arr

    T = hp.rollout
    buf_x = torch.zeros((T, k, x.shape[1]))
    buf_a = torch.zeros((T, k, len(nvec)), dtype=torch.long)
    buf_logp, buf_r, buf_done, buf_v = (torch.zeros((T, k)) for _ in range(4))
    while not run.done:
        frac = min(run.total_steps / run.train_steps, 1.0)
        for group in opt.param_groups:
            group["lr"] = hp.lr + frac * (hp.lr_final - hp.lr)
        for t in range(T):
            with torch.no_grad():
                action, logp, _, value = net.act(x)
            act = action.numpy()
            obs, reward, term, trunc, info = envs.step(act[:, 0] if len(nvec) == 1 else act)
            r = torch.as_tensor(reward, dtype=torch.float32)
            if "_final_obs" in info and trunc.any():
                # Bootstrap truncated phases from their last observation.
                idx = np.flatnonzero(trunc & info["_final_obs"])
                finals = {
                    key: np.stack([info["final_obs"][i][key] for i in idx])
                    for key in info["final_obs"][idx[0]]
                }
                with torch.no_grad():
                    r[idx] += hp.gamma * net.value(flatten(finals))
            buf_x[t], buf_a[t], buf_logp[t], buf_v[t], buf_r[t] = x, action, logp, value, r
            buf_done[t] = torch.as_tensor(term | trunc, dtype=torch.float32)
            x = flatten(obs)
            run.after_step(policy)  # evaluates at checkpoints (reported to trial.report)
            if run.done:
                break
        with torch.no_grad():
            next_v = net.value(x)
            adv = torch.zeros_like(buf_r)
            last = torch.zeros(k)
            for t in reversed(range(T)):
                nv = next_v if t == T - 1 else buf_v[t + 1]
                nonterminal = 1.0 - buf_done[t]
                delta = buf_r[t] + hp.gamma * nv * nonterminal - buf_v[t]
                last = delta + hp.gamma * hp.gae_lambda * nonterminal * last
                adv[t] = last
            ret = adv + buf_v
        bx, ba, blogp = buf_x.reshape(T * k, -1), buf_a.reshape(T * k, -1), buf_logp.reshape(-1)
        badv, bret, bv = adv.reshape(-1), ret.reshape(-1), buf_v.reshape(-1)
        n = T * k
        mb = n // hp.minibatches
        for _ in range(hp.epochs):
            perm = torch.randperm(n)
            for i in range(0, n, mb):
                j = perm[i : i + mb]
                _, logp, ent, v = net.act(bx[j], ba[j])
                ratio = (logp - blogp[j]).exp()
                ad = (badv[j] - badv[j].mean()) / (badv[j].std() + 1e-8)
                pg = torch.max(-ad * ratio, -ad * ratio.clamp(1 - hp.clip, 1 + hp.clip)).mean()
                v_clip = bv[j] + (v - bv[j]).clamp(-hp.clip, hp.clip)
                vl = 0.5 * torch.max((v - bret[j]) ** 2, (v_clip - bret[j]) ** 2).mean()
                loss = pg + hp.vf_coef * vl - hp.ent_coef * ent.mean()
                opt.zero_grad()
                loss.backward()
                nn.utils.clip_grad_norm_(net.parameters(), 0.5)
                opt.step()


def main() -> None:
    p = argparse.ArgumentParser(description="PPO (PyTorch) on an spp_bench task")
    p.add_argument("--task", default="spp", choices=sorted(GYM_IDS))
    p.add_argument("--regime", default="ours-std")
    p.add_argument("--splits", default=None, help="comma-separated eval splits")
    p.add_argument("--train-steps", type=int, default=500_000)
    p.add_argument("--eval-every", type=int, default=50_000)
    p.add_argument("--episodes", type=int, default=None)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--num-envs", type=int, default=None)
    for name, value in DEFAULTS.items():
        p.add_argument(f"--{name.replace('_', '-')}", type=type(value), default=value)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--out", default="runs")
    p.add_argument("--run-id", default=None)
    a = p.parse_args()
    if a.splits:
        splits = a.splits.split(",")
    else:  # the training split and the first evaluation split
        task = next(t for t in spp_bench.tasks() if t["name"] == a.task)
        splits = [s["name"] for s in task["splits"]][:2]
    point = Point(
        task=a.task,
        splits=tuple(splits),
        agent="python:ppo_torch.py:train",
        regime=a.regime,
        seed=a.seed,
        train_steps=a.train_steps,
        eval_every=a.eval_every,
        episodes=a.episodes,
        envs=a.num_envs,
        threads=a.threads,
        agent_options=tuple((k, str(getattr(a, k))) for k in DEFAULTS),
        run_id=a.run_id or f"{a.task}-ppo-torch-{a.regime}-s{a.seed}-{int(time.time())}",
    )

    def show(m: dict) -> None:
        success = "  ".join(f"{k[8:]} {v:.3f}" for k, v in m.items() if k.startswith("success/"))
        print(f"[{m['env_steps']:>9,}] success {success}, resets {m['resets']}")

    trial = Trial(point=point, out=Path(a.out), report=show)
    start = time.time()
    train(trial)
    run = trial.run
    assert run is not None
    complete = run.close()
    c = run.env.counters
    print(
        f"done in {time.time() - start:.0f} s: {run.total_steps:,} steps, {c['resets']} resets "
        f"({c['resets_by_cause']}), run folder {run.path} ({'complete' if complete else 'partial'})"
    )


if __name__ == "__main__":
    main()
