"""Python policies as the Rust evaluation calls them: ``(obs, seeds, episode_start, prompts)``."""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import Any

import numpy as np
from gymnasium import spaces

from spp_bench import _actions

#: A policy: ``policy(obs) -> actions``, ``policy(obs, seeds, episode_start) -> actions`` or
#: ``policy(obs, seeds, episode_start, prompts) -> actions`` (``prompts``: each episode's
#: instruction, a list of str), or the name of a Rust agent (``"random"``, ``"oracle"``) or a
#: PPO checkpoint folder.
Policy = Callable[..., Any] | str


def _arity(fn: Callable[..., Any]) -> int:
    try:
        params = inspect.signature(fn).parameters.values()
    except (TypeError, ValueError):
        return 1
    if any(p.kind == p.VAR_POSITIONAL for p in params):
        return 4
    positional = [p for p in params if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
    return 4 if len(positional) >= 4 else 3 if len(positional) >= 3 else 1


def adapt(policy: Policy, action_space: spaces.Space[Any]) -> Policy:
    """The callable the Rust evaluation calls: the user's policy with its actions turned into
    the dtype the core reads (a Rust agent name passes through unchanged)."""
    if isinstance(policy, str):
        return policy
    if not callable(policy):
        raise TypeError(
            "policy must be a callable policy(obs) -> actions (or policy(obs, seeds, "
            "episode_start[, prompts])), or a Rust agent name such as 'random' or 'oracle'"
        )
    arity = _arity(policy)

    def call(
        obs: dict[str, np.ndarray], seeds: np.ndarray, first: np.ndarray, prompts: list[str]
    ) -> np.ndarray:
        n = len(seeds)
        if arity == 4:
            actions = policy(obs, seeds, first, prompts)
        elif arity == 3:
            actions = policy(obs, seeds, first)
        else:
            actions = policy(obs)
        return _actions.batch(actions, action_space, n)

    return call
