"""``Env``: one spp-bench env as a Gymnasium ``Env`` (a ``VectorEnv`` of one, unbatched).

An episode is a phase. After ``terminated`` or ``truncated``, call ``reset()`` as usual: it
resolves the phase end (the regime decides whether a reset follows; a phase end alone is not
a reset) and returns the next phase's first observation. ``reset(seed=s)`` starts a new run.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode

from spp_bench._spaces import RESET_CAUSES
from spp_bench.vector import RENDER_FPS, VectorEnv


def _unbatch(obs: dict[str, np.ndarray]) -> dict[str, Any]:
    return {k: v[0] for k, v in obs.items()}


def _scalar_info(info: dict[str, Any]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in info.items():
        if key.startswith("_"):
            continue
        mask = info.get(f"_{key}")
        if mask is not None and not bool(mask[0]):
            continue
        item = value[0]
        out[key] = item.item() if isinstance(item, np.generic) else item
    return out


class Env(gym.Env[dict[str, np.ndarray], Any]):
    """One env of a task under a reset regime.

    Takes the keyword arguments of ``VectorEnv`` except ``num_envs`` and ``autoreset_mode``.
    Observations are the single-env dict (``rgb (H, W, 3) uint8`` per camera, ``proprio``,
    ``goal``, ``goal_kind``); ``info`` carries ``success``, ``failed_action``,
    ``phase_end``, ``goal_kind`` every step and ``reset``/``reset_cause``/``prompt`` when a
    phase end is resolved by ``reset()``.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": RENDER_FPS}

    def __init__(self, task: str, **kwargs: Any) -> None:
        for bad in ("num_envs", "autoreset_mode"):
            if bad in kwargs:
                raise TypeError(f"Env takes no {bad!r}; use gym.make_vec for several envs")
        kwargs.pop("max_episode_steps", None)
        self._vec = VectorEnv(task, 1, autoreset_mode=AutoresetMode.NEXT_STEP, **kwargs)
        self.observation_space = self._vec.single_observation_space
        self.action_space = self._vec.single_action_space
        self.render_mode = kwargs.get("render_mode")
        self._ended = False
        self._obs: dict[str, Any] | None = None

    @property
    def vector_env(self) -> VectorEnv:
        """The underlying one-env ``VectorEnv`` (counters, ``request_reset``...)."""
        return self._vec

    @property
    def counters(self) -> dict[str, Any]:
        """The run's counters (as in ``run.json``)."""
        return self._vec.counters

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, Any], dict[str, Any]]:
        """Starts a run (``seed`` given, or first call), continues after a phase end (the
        regime decides about a reset), or, mid-phase, asks for an agent reset at the phase
        end and returns the current observation (``info["reset_requested"]``)."""
        super().reset(seed=seed)
        if options:
            raise ValueError(f"unknown reset options {sorted(options)}; accepted: none")
        if seed is not None or not self._vec.started:
            obs, info = self._vec.reset(seed=seed)
            self._ended = False
            self._obs = _unbatch(obs)
            return self._obs, _scalar_info(info)
        if self._ended:
            obs, resolved, cause, prompts = self._vec._native.resolve()
            self._vec._last_obs = obs
            self._ended = False
            self._obs = _unbatch(obs)
            code = int(cause[0])
            info: dict[str, Any] = {"reset": code >= 0, "prompt": prompts[0]}
            if code >= 0:
                info["reset_cause"] = RESET_CAUSES[code]
            return self._obs, info
        self._vec.request_reset([0])
        assert self._obs is not None
        return self._obs, {"reset_requested": True}

    def step(self, action: Any) -> tuple[dict[str, Any], float, bool, bool, dict[str, Any]]:
        """Steps the env; raises ``RuntimeError`` if the phase ended and ``reset()`` was not
        called (the phase end must be resolved first)."""
        if self._ended:
            raise RuntimeError(
                "the phase ended: call reset() to continue (a phase end is not a reset; the "
                "regime decides whether one follows)"
            )
        obs, reward, terminated, truncated, info = self._vec.step(np.asarray([action]))
        self._obs = _unbatch(obs)
        self._ended = bool(terminated[0] or truncated[0])
        return (
            self._obs,
            float(reward[0]),
            bool(terminated[0]),
            bool(truncated[0]),
            _scalar_info(info),
        )

    def render(self) -> np.ndarray | None:
        """With ``render_mode="rgb_array"``: a frame of the scene, ``uint8 (H, W, 3)`` (see
        ``VectorEnv.render``); ``None`` without a render mode."""
        frames = self._vec.render()
        return None if frames is None else frames[0]

    def close(self) -> None:
        """Releases the env."""
        self._vec.close()
