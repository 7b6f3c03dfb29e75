"""``evaluate``: the official seeded evaluation of a policy on one split, without training."""

from __future__ import annotations

import json
from typing import Any

from spp_bench import _native
from spp_bench._policy import Policy, adapt
from spp_bench._vector_args import options_of
from spp_bench.vector import VectorEnv, default_threads


def evaluate(
    policy: Policy,
    task: str,
    split: str,
    episodes: int | None = None,
    *,
    obs_mode: str = "state",
    options: dict[str, Any] | None = None,
    greedy: bool = False,
    threads: int | None = None,
    agent_name: str = "python-policy",
) -> dict[str, Any]:
    """Evaluates ``policy`` on ``split`` of ``task`` exactly as ``spp-bench run`` does.

    Task ``i`` of the split is reset with the documented hash of (task ID, split, i); each
    episode is episodic with task goals only, up to the task's evaluation length; evaluation
    resets are never counted. Episodes run ``16`` at a time in lockstep, so ``policy`` gets a
    batch: ``policy(obs) -> actions`` with ``obs`` the batched dict (as from
    ``VectorEnv.step``), or ``policy(obs, seeds, episode_start)`` where ``seeds`` is a
    ``uint64`` per episode from its seeded ``agent`` stream (sample from
    ``np.random.default_rng(seed)`` to be reproducible) and ``episode_start`` a bool per
    episode, or ``policy(obs, seeds, episode_start, prompts)`` with ``prompts`` each
    episode's instruction (a list of str, ``info["prompt"]`` in training). ``policy`` may
    also be a Rust agent name (``"random"``, ``"oracle"``).

    In state mode the policy's ``obs`` carries the task's ``state`` vector, as in training.
    ``threads`` (default one per core) never changes a number.

    Evaluation takes no run seed on purpose: every evaluation of a split uses the same tasks,
    so two agents' numbers are comparable.

    Returns:
        The ``eval.jsonl`` record: ``successes``, ``episodes``, ``success_rate``,
        ``success_ci95`` (Wilson), ``mean_return``, ``mean_length``, ``metrics`` (SPL...),
        ``episode_success`` (``"0110..."`` in task order).
    """
    probe = VectorEnv(task, 1, obs_mode=obs_mode, options=options)
    call = adapt(policy, probe.single_action_space)
    probe.close()
    request = dict(
        task=task,
        split=split,
        episodes=episodes,
        obs_mode=obs_mode,
        options=options_of(options),
        greedy=bool(greedy),
        threads=int(default_threads() if threads is None else threads),
        agent_name=agent_name,
    )
    record = _native.evaluate(call, json.dumps(request))
    return json.loads(record)
