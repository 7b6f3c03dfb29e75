"""Stable-Baselines3 adapter: ``spp_bench.sb3.wrap(vec_env)`` is an SB3 ``VecEnv``.

SB3 resets a sub-env inside the step that ends its episode and expects the ended episode's
last observation in ``infos[i]["terminal_observation"]``: that is Gymnasium's ``SAME_STEP``
mode, so the wrapped env must be made with ``autoreset_mode="same-step"``. Each ``info``
also carries ``is_success`` (SB3 logs its mean), ``TimeLimit.truncated``, ``reset`` and
``reset_cause`` at phase ends. The harness still decides and counts resets: SB3's notion of
"done" is a phase end, and SB3's ``reset()`` at the start of ``learn()`` does not restart a
started env (its run, seed and counters continue).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from gymnasium.vector import AutoresetMode

from spp_bench.vector import VectorEnv


def _base() -> type:
    try:
        from stable_baselines3.common.vec_env.base_vec_env import VecEnv as SB3VecEnv
    except ImportError as e:  # pragma: no cover - depends on the optional extra
        raise ImportError(
            "spp_bench.sb3 needs stable-baselines3: pip install './python[sb3]'"
        ) from e
    return SB3VecEnv


def wrap(vec_env: Any) -> Any:
    """Wraps an spp_bench ``VectorEnv`` (``SAME_STEP`` mode) as an SB3 ``VecEnv``."""
    inner = vec_env.unwrapped if hasattr(vec_env, "unwrapped") else vec_env
    if not isinstance(inner, VectorEnv):
        raise TypeError(f"wrap takes an spp_bench VectorEnv, got {type(vec_env).__name__}")
    if inner.autoreset_mode != AutoresetMode.SAME_STEP:
        raise ValueError(
            "SB3 needs autoreset_mode='same-step' (it reads terminal_observation); got "
            f"{inner.autoreset_mode}: gym.make_vec(..., autoreset_mode='same-step')"
        )
    base = _base()

    class SppSB3VecEnv(base):  # type: ignore[misc, valid-type]
        """An spp_bench vector env behind SB3's ``VecEnv`` API."""

        def __init__(self, env: VectorEnv) -> None:
            super().__init__(env.num_envs, env.single_observation_space, env.single_action_space)
            self.env = env
            self._actions: np.ndarray | None = None

        def reset(self) -> Any:
            # SB3 calls reset() at the start of learn(). A started env keeps its run (its seed
            # and counters); only a fresh one is started, with SB3's seed if it set one.
            seeds = getattr(self, "_seeds", None) or [None]
            self._reset_seeds()
            if self.env.started:
                return self.env.last_observation
            seed = seeds[0] if seeds[0] is not None else self.env.seed
            obs, _ = self.env.reset(seed=seed)
            return obs

        def step_async(self, actions: np.ndarray) -> None:
            self._actions = actions

        def step_wait(self) -> Any:
            assert self._actions is not None, "step_async first"
            obs, rewards, terminated, truncated, info = self.env.step(self._actions)
            dones = terminated | truncated
            infos: list[dict[str, Any]] = []
            for i in range(self.num_envs):
                item: dict[str, Any] = {
                    "is_success": bool(info["success"][i]),
                    "TimeLimit.truncated": bool(truncated[i] and not terminated[i]),
                }
                if dones[i]:
                    item["terminal_observation"] = info["final_obs"][i]
                    item["reset"] = bool(info["reset"][i])
                    if info["_reset_cause"][i]:
                        item["reset_cause"] = info["reset_cause"][i]
                infos.append(item)
            return obs, rewards.astype(np.float32), dones, infos

        def close(self) -> None:
            self.env.close()

        def _indices(self, indices: Any) -> Sequence[int]:
            if indices is None:
                return range(self.num_envs)
            return [indices] if isinstance(indices, int) else list(indices)

        def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
            return [getattr(self.env, attr_name) for _ in self._indices(indices)]

        def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
            raise AttributeError("spp_bench envs have no per-env attributes to set")

        def env_method(
            self, method_name: str, *args: Any, indices: Any = None, **kwargs: Any
        ) -> list[Any]:
            raise AttributeError("spp_bench envs step in lockstep; call the VectorEnv directly")

        def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
            return [False for _ in self._indices(indices)]

    return SppSB3VecEnv(inner)
