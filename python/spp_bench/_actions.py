"""Actions from user code to the dtype and shape the Rust core reads."""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces


def _describe(space: spaces.Space[Any]) -> str:
    if isinstance(space, spaces.Discrete):
        return f"integers in 0..{int(space.n) - 1}"
    if isinstance(space, spaces.MultiDiscrete):
        return f"integer rows in 0..nvec-1 with nvec={space.nvec.tolist()}"
    if isinstance(space, spaces.Box):
        return f"float rows in [{space.low.tolist()}, {space.high.tolist()}]"
    return str(space)


def batch(actions: Any, space: spaces.Space[Any], num_envs: int) -> np.ndarray:
    """``actions`` for ``num_envs`` envs of ``space`` as a C-contiguous array.

    Discrete and multi-discrete spaces take integer arrays (any integer dtype; cast to int64),
    box spaces float arrays (cast to float32). Raises ``TypeError`` for another dtype and
    ``ValueError`` for a wrong shape; the Rust core checks the values (range, NaN).
    """
    array = np.asarray(actions)
    if isinstance(space, spaces.Discrete | spaces.MultiDiscrete):
        if array.dtype == np.bool_ or not np.issubdtype(array.dtype, np.integer):
            raise TypeError(
                f"actions have dtype {array.dtype}; the action space {space} takes "
                f"{_describe(space)} (any integer dtype)"
            )
        expected = (
            (num_envs,) if isinstance(space, spaces.Discrete) else (num_envs, len(space.nvec))
        )
        array = np.ascontiguousarray(array, dtype=np.int64)
    elif isinstance(space, spaces.Box):
        if not np.issubdtype(array.dtype, np.floating):
            raise TypeError(
                f"actions have dtype {array.dtype}; the action space {space} takes "
                f"{_describe(space)} (a float dtype)"
            )
        expected = (num_envs, *space.shape)
        array = np.ascontiguousarray(array, dtype=np.float32)
    else:
        raise TypeError(f"unsupported action space {space}")
    if array.shape != expected:
        raise ValueError(
            f"actions have shape {array.shape}, expected {expected} ({num_envs} envs of "
            f"{_describe(space)})"
        )
    return array
