"""Gymnasium spaces from a task spec (the Rust ``TaskSpec``, read once per env)."""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

import numpy as np
from gymnasium import spaces

from spp_bench import _native

#: Goal kinds in the order of their ``goal_kind`` codes (the order Rust owns).
GOAL_KINDS: tuple[str, ...] = tuple(_native.goal_kinds())
#: Reset causes in the order of their codes in ``info["reset_cause"]`` (the order Rust owns).
RESET_CAUSES: tuple[str, ...] = tuple(_native.reset_causes())


@dataclass(frozen=True)
class TaskInfo:
    """What a task instance looks like, from the Rust spec.

    Attributes:
        id: versioned task ID (``spp-v1``).
        spec: the whole spec as a dict (spaces, ``phase_len``, protocol ``defaults``).
        observation_space: the single-env observation space (a ``Dict``).
        action_space: the single-env action space.
    """

    id: str
    spec: dict[str, Any]
    observation_space: spaces.Dict
    action_space: spaces.Space[Any]


def _box(bounds: tuple[np.ndarray, np.ndarray]) -> spaces.Box:
    low, high = bounds
    return spaces.Box(low=low.astype(np.float32), high=high.astype(np.float32), dtype=np.float32)


def action_space(space: dict[str, Any]) -> spaces.Space[Any]:
    """The Gymnasium action space of a Rust ``Space`` (as parsed from JSON)."""
    kind = space["type"]
    if kind == "discrete":
        return spaces.Discrete(int(space["n"]))
    if kind == "multi-discrete":
        return spaces.MultiDiscrete(np.asarray(space["nvec"], dtype=np.int64))
    if kind == "box":
        low = np.asarray(space["low"], dtype=np.float32)
        high = np.asarray(space["high"], dtype=np.float32)
        return spaces.Box(low=low, high=high, dtype=np.float32)
    raise ValueError(f"unknown action space type {kind!r}")


def task_info(spec_json: str, bounds: dict[str, tuple[np.ndarray, np.ndarray]]) -> TaskInfo:
    """Builds the spaces of a task from its spec JSON and its vector bounds."""
    spec = json.loads(spec_json)
    fields: dict[str, spaces.Space[Any]] = {}
    for cam in spec["observation_space"]["cameras"]:
        shape = (int(cam["height"]), int(cam["width"]), 3)
        fields[cam["name"]] = spaces.Box(low=0, high=255, shape=shape, dtype=np.uint8)
    fields["proprio"] = _box(bounds["proprio"])
    fields["goal"] = _box(bounds["goal"])
    fields["goal_kind"] = spaces.Discrete(len(GOAL_KINDS))
    if "state" in bounds:
        fields["state"] = _box(bounds["state"])
    task_id = f"{spec['id']['name']}-v{spec['id']['version']}"
    return TaskInfo(
        id=task_id,
        spec=spec,
        observation_space=spaces.Dict(fields),
        action_space=action_space(spec["action_space"]),
    )
