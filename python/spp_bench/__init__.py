"""spp_bench: the reset-minimizing RL benchmark as Gymnasium environments.

``import spp_bench`` registers the tasks with Gymnasium::

    import gymnasium as gym
    import spp_bench

    envs = gym.make_vec("spp_bench/SPP-v2", num_envs=16, regime="ours-std")
    env = gym.make("spp_bench/Line-v1", regime="episodic")

The ids are ``spp_bench/SPP-v2``, ``spp_bench/SawyerPeg-v3``, ``spp_bench/ObjectNav-v1`` and
``spp_bench/Line-v1`` (the version is the Rust task's). Everything that decides the numbers
(phases, regimes, reset counting, evaluation seeding, result files) runs in the Rust
harness, the same code as the ``spp-bench`` command line.
"""

from __future__ import annotations

import json
from typing import Any

import gymnasium as gym

from spp_bench import _native, checkpoint
from spp_bench._spaces import GOAL_KINDS, RESET_CAUSES, TaskInfo
from spp_bench.env import Env
from spp_bench.evaluation import evaluate
from spp_bench.run import Run
from spp_bench.vector import VectorEnv

__all__ = [
    "GOAL_KINDS",
    "RESET_CAUSES",
    "Env",
    "Run",
    "TaskInfo",
    "VectorEnv",
    "__version__",
    "checkpoint",
    "env_ids",
    "evaluate",
    "tasks",
]

__version__, __git_commit__ = _native.build_info()

_GYM_NAMES = {"spp": "SPP", "sawyer-peg": "SawyerPeg", "objectnav": "ObjectNav", "line": "Line"}


def tasks() -> list[dict[str, Any]]:
    """The registered tasks: ``id``, ``name``, ``description``, ``splits`` (name, role,
    episodes), ``obs_modes`` and ``options``."""
    return json.loads(_native.tasks_json())


def env_ids() -> dict[str, str]:
    """Gymnasium id -> Rust task name, for every registered task."""
    ids = {}
    for t in tasks():
        name = _GYM_NAMES.get(t["name"], t["name"].title().replace("-", ""))
        version = t["id"].rsplit("-v", 1)[1]
        ids[f"spp_bench/{name}-v{version}"] = t["name"]
    return ids


def _register() -> None:
    for gym_id, task in env_ids().items():
        if gym_id in gym.registry:
            continue
        gym.register(
            id=gym_id,
            entry_point="spp_bench.env:Env",
            vector_entry_point="spp_bench.vector:VectorEnv",
            kwargs={"task": task},
            disable_env_checker=True,
        )


_register()
