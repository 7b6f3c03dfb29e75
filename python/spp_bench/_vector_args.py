"""The arguments of ``VectorEnv`` checked and turned into the native env's request (every
value is checked again in Rust, which words the errors about names)."""

from __future__ import annotations

import json
from typing import Any

import numpy as np
from gymnasium.vector import AutoresetMode

from spp_bench import _native


def native_env(
    task: str,
    regime: str,
    obs_mode: str,
    options: dict[str, str],
    num_envs: int,
    seed: int,
    threads: int,
    autoreset: str,
    split: str | None = None,
    start: str = "reset",
) -> _native.NativeVecEnv:
    """The native env of these settings (one typed request; Rust checks every value)."""
    request: dict[str, Any] = dict(
        task=task,
        regime=regime,
        obs_mode=obs_mode,
        options=options,
        num_envs=num_envs,
        seed=seed,
        threads=threads,
        autoreset=autoreset,
        start=start,
    )
    if split is not None:
        request["split"] = split
    return _native.NativeVecEnv(json.dumps(request))


def options_of(options: dict[str, Any] | None) -> dict[str, str]:
    if options is None:
        return {}
    if not isinstance(options, dict):
        raise TypeError(f"options must be a dict of task options, got {type(options).__name__}")
    return {str(k): str(v).lower() if isinstance(v, bool) else str(v) for k, v in options.items()}


def autoreset_of(mode: AutoresetMode | str) -> AutoresetMode:
    """Accepts the enum or its name in any spelling (``"same-step"``, ``"SameStep"``)."""
    if not isinstance(mode, AutoresetMode):
        key = str(mode).replace("-", "").replace("_", "").lower()
        named = {m.value.lower(): m for m in AutoresetMode}
        if key not in named:
            raise ValueError(
                f"autoreset_mode {mode!r}; accepted: AutoresetMode.NEXT_STEP ('next-step'), "
                "AutoresetMode.SAME_STEP ('same-step')"
            )
        mode = named[key]
    if mode not in (AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP):
        raise ValueError(
            f"autoreset_mode {mode.value!r} is not supported (the harness decides resets); "
            "accepted: AutoresetMode.NEXT_STEP ('next-step'), AutoresetMode.SAME_STEP ('same-step')"
        )
    return mode


def seed_of(seed: Any) -> int:
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or not 0 <= seed < 2**64:
        raise ValueError(f"seed {seed!r}; accepted: one integer in 0..2**64-1 for all envs")
    return int(seed)
