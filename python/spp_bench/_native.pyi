"""Type stubs of the native core (``spp_bench._native``). Use the Python classes instead."""

from collections.abc import Callable
from typing import Any

import numpy as np

class NativeVecEnv:
    def __init__(
        self,
        task: str,
        regime: str,
        obs_mode: str,
        options: dict[str, str],
        num_envs: int,
        seed: int,
        threads: int,
        autoreset: str,
    ) -> None: ...
    def spec_json(self) -> str: ...
    def bounds(self) -> dict[str, tuple[np.ndarray, np.ndarray]]: ...
    def reset(self, seed: int) -> tuple[dict[str, np.ndarray], list[str | None]]: ...
    def request_reset(self, env_ids: list[int]) -> None: ...
    def step(
        self, actions: np.ndarray
    ) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]: ...
    def resolve(
        self,
    ) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray, list[str | None]]: ...
    def sample_agent_actions(self) -> np.ndarray: ...
    def render(self, env: int) -> np.ndarray: ...
    def counters_json(self) -> str: ...
    def env_counters_json(self) -> str: ...
    def total_steps(self) -> int: ...
    def privileged_states(self) -> np.ndarray: ...
    def attach_run(self, request_json: str, save: Callable[[str], Any] | None = None) -> str: ...
    def resume_run(
        self,
        dir: str,
        request_json: str,
        seed: int | None = None,
        save: Callable[[str], Any] | None = None,
        load: Callable[[str], Any] | None = None,
    ) -> tuple[str, dict[str, np.ndarray], list[str], int, str | None, list[str]]: ...
    def run_after_step(self, policy: Callable[..., Any] | str) -> list[str]: ...
    def finish_run(self) -> bool: ...
    def close(self) -> None: ...

def evaluate(
    policy: Callable[..., Any] | str,
    task: str,
    split: str,
    episodes: int | None,
    obs_mode: str,
    options: dict[str, str],
    greedy: bool,
    threads: int,
    agent_name: str,
) -> str: ...
def tasks_json() -> str: ...
def rust_agents() -> list[tuple[str, str]]: ...
def build_info() -> tuple[str, str]: ...
def limits() -> tuple[int, int, int]:
    """The bounds of a run's counts: (most envs, most threads, most episodes per split)."""

def goal_kinds() -> list[str]:
    """Goal kind names in the order of their ``goal_kind`` codes."""

def reset_causes() -> list[str]:
    """Reset cause names in the order of their ``info["reset_cause"]`` codes."""

class RunInterrupted(RuntimeError):
    """A run stopped at its test hook ``interrupt_at_step``; args: (message, steps, folder)."""

def train_run(
    plan_json: str | None = None,
    *,
    resume: str | None = None,
    threads: int = 1,
    command_line: list[str] = ...,
    interrupt_at_step: int | None = None,
    on_eval: Callable[[str], None] | None = None,
    keep_checkpoints: int | None = None,
    allow_commit_change: bool = False,
) -> str: ...
def check_run(plan_json: str) -> None: ...
def write_report(runs: list[str], out: str) -> str: ...
