"""``VectorEnv``: K envs of one spp-bench task in lockstep, as a Gymnasium vector env.

The envs step in Rust (the GIL is released); observations arrive as numpy arrays with a
leading ``num_envs`` axis. A Gymnasium *episode* here is a **phase**: one goal, at most the
task's phase budget of steps. A phase end is not a reset: the reset regime decides whether a
reset follows, and every reset is counted (``counters``), as in ``spp-bench run``.
"""

from __future__ import annotations

import json
import os
import warnings
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.error import ClosedEnvironmentError
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space

from spp_bench import _actions, _native
from spp_bench._spaces import GOAL_KINDS, RESET_CAUSES, TaskInfo, task_info
from spp_bench._vector_args import autoreset_of, native_env, options_of, seed_of

_GOAL_KIND_NAMES = np.array(GOAL_KINDS, dtype=object)
_CAUSE_NAMES = np.array((None, *RESET_CAUSES), dtype=object)


RENDER_MODES = (None, "rgb_array")
"""Gymnasium render modes the envs accept."""

RENDER_FPS = 10
"""The playback rate ``metadata["render_fps"]`` declares for recorded videos (env steps per
second of video; the tasks' specs hold no wall-clock control rate)."""


#: The bounds Rust owns (``spp_runner::limits``, the CLI's too): most envs, threads, and
#: evaluation episodes per split.
MAX_ENVS, MAX_THREADS, MAX_EPISODES = _native.limits()


def default_threads() -> int:
    """Worker threads when none are given: one per core (at most ``MAX_THREADS``)."""
    return max(1, min(os.cpu_count() or 1, MAX_THREADS))


class VectorEnv(gym.vector.VectorEnv):
    """K envs of one task under a reset regime, stepped together in Rust.

    Args:
        task: task name (``spp``, ``sawyer-peg``, ``objectnav``, ``line``).
        num_envs: K; defaults to the task's protocol value (SPP 16, Sawyer-Peg 8,
            RM-ObjectNav 60). K is part of the protocol: each env's initial reset counts.
        split: the split resets draw from (default: the task's training split, ``train`` or
            ``in-domain``, the protocol's). Any split of the task is accepted for data
            collection (``spp_bench.datasets``); ``spp_bench.Run`` refuses an env on another
            split than the training split (evaluation splits go to ``Run`` or ``evaluate``).
        start: what follows every reset: ``"reset"`` (the protocol: the reset's start state
            and the task goal) or ``"solved"`` (the task's forward oracle first solves the
            task, then the phase has the backward goal and succeeds by the task's start-state
            test: backward demonstrations; SPP, Sawyer-Peg and the line world). The oracle's
            steps count in ``counters["scripted"]`` and in the env steps.
        regime: any ``spp-bench run --regime`` value (``episodic``, ``periodic-10k``,
            ``fb-rl-gt``, ``ours-std``, ``ours-l2:threshold=0.1``...).
        obs_mode: ``state`` or ``rgb``.
        seed: **deprecated** (Gymnasium's one seed door is ``reset(seed=...)``, and
            Gymnasium's own vector envs take no seed): the run seed of a first ``reset()``
            called without one (warns). Give the seed to ``reset(seed=s)``: every env's named
            RNG streams derive from it and the env index; a first ``reset()`` without any
            seed starts run seed 0, so an unseeded script is still reproducible.
        options: task options (``{"budget": 2}``), as ``spp-bench run --option``.
        threads: worker threads for stepping and rendering (results never depend on it);
            default ``None``: one per core (``os.cpu_count()``), as ``spp-bench run`` does.
            Camera envs render on every thread (a renderer per core).
        autoreset_mode: ``NEXT_STEP`` (default; RLlib, CleanRL) or ``SAME_STEP`` (SB3).
        render_mode: ``None`` or ``"rgb_array"`` (``render()`` returns a frame per env).

    Observations (``obs``, a dict): one ``uint8 (num_envs, H, W, 3)`` array per camera (rgb
    mode), ``proprio`` and ``goal`` ``float32 (num_envs, D)``, ``goal_kind`` ``int64
    (num_envs,)`` (0 task, 1 random, 2 backward), and in state mode ``state`` ``float32
    (num_envs, D)``: the task's state vector, the low-dimensional stand-in for the cameras
    (SPP: hand to object and object to goal in the robot's frame; Sawyer-Peg: 4 stacked frames
    of tool centre, finger opening, peg and goal; docs/python.md "Observations"). The Rust PPO
    reads it too; it is part of the ``state`` track, not an oracle channel (that is
    ``privileged_states()``).

    ``info`` keys (each with a boolean ``_key`` mask): ``success``, ``failed_action``,
    ``phase_end`` (envs that stepped); ``reset`` (a phase end was resolved: did a reset
    follow?), ``reset_cause`` (``initial``, ``regime``, ``agent``, ``ground-truth``,
    ``fault``), ``prompt`` (the new phase's instruction); ``goal_kind`` (names, all envs);
    ``final_obs`` in ``SAME_STEP`` mode.
    """

    def __init__(
        self,
        task: str,
        num_envs: int | None = None,
        *,
        split: str | None = None,
        regime: str = "episodic",
        obs_mode: str = "state",
        seed: int | None = None,
        options: dict[str, Any] | None = None,
        threads: int | None = None,
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
        render_mode: str | None = None,
        start: str = "reset",
    ) -> None:
        if render_mode not in RENDER_MODES:
            raise ValueError(
                f"render_mode {render_mode!r}; accepted: None, 'rgb_array' (a frame of each "
                "env's scene; camera images are also observations in obs_mode='rgb')"
            )
        mode = autoreset_of(autoreset_mode)
        tasks = {t["name"]: t for t in json.loads(_native.tasks_json())}
        tasks.update({t["id"]: t for t in list(tasks.values())})
        if task not in tasks:
            # The native layer words the did-you-mean error.
            native_env(task, regime, obs_mode, {}, 1, 0, 1, "next-step")
        if split is not None and not isinstance(split, str):
            raise TypeError(f"split must be a split name or None, got {split!r}")
        if not isinstance(start, str):
            raise TypeError(f"start must be 'reset' or 'solved', got {start!r}")
        if num_envs is None:
            probe = native_env(task, regime, obs_mode, options_of(options), 1, 0, 1, "next-step")
            num_envs = int(json.loads(probe.spec_json())["defaults"]["num_envs"])
        if isinstance(num_envs, bool) or not isinstance(num_envs, int | np.integer):
            raise TypeError(f"num_envs must be an integer, got {num_envs!r}")
        threads = default_threads() if threads is None else threads
        if isinstance(threads, bool) or not isinstance(threads, int | np.integer):
            raise TypeError(f"threads must be an integer or None, got {threads!r}")
        if seed is not None:
            warnings.warn(
                "VectorEnv(seed=...) and gym.make(..., seed=...) are deprecated: as in "
                "Gymnasium, give the seed to reset(seed=...) (it is used only as the run seed "
                "of a first reset() without one)",
                DeprecationWarning,
                stacklevel=3,
            )
        self._seed_value = seed_of(0 if seed is None else seed)
        self._native = native_env(
            task,
            regime,
            obs_mode,
            options_of(options),
            int(num_envs),
            self._seed_value,
            int(threads),
            "next-step" if mode == AutoresetMode.NEXT_STEP else "same-step",
            split,
            start,
        )
        info = task_info(self._native.spec_json(), dict(self._native.bounds()))
        self.task_info: TaskInfo = info
        """The task's ID, spec and single-env spaces."""
        self.task = task
        self.split = split
        """The split resets draw from (``None``: the training split)."""
        self.start = start
        """What follows every reset (``reset`` or ``solved``)."""
        self.regime = regime
        self.obs_mode = obs_mode
        self.num_envs = int(num_envs)
        self.single_observation_space = info.observation_space
        self.single_action_space = info.action_space
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.metadata = {
            "autoreset_mode": mode,
            "render_modes": ["rgb_array"],
            "render_fps": RENDER_FPS,
        }
        self.render_mode = render_mode
        self._started = False
        self._closed = False
        self._last_obs: dict[str, np.ndarray] | None = None

    def _check_open(self) -> None:
        if self._closed:
            raise ClosedEnvironmentError(f"this {self.task} vector env is closed")

    @property
    def autoreset_mode(self) -> AutoresetMode:
        """How ended phases are resolved (``NEXT_STEP`` or ``SAME_STEP``)."""
        return self.metadata["autoreset_mode"]

    @property
    def seed(self) -> int:
        """The run seed of the current run (the last ``reset(seed=...)``)."""
        return self._seed_value

    @property
    def started(self) -> bool:
        """Whether ``reset`` has built the envs."""
        return self._started

    @property
    def last_observation(self) -> dict[str, np.ndarray]:
        """The observations returned by the last ``reset`` or ``step``."""
        if self._last_obs is None:
            raise RuntimeError("call reset() first")
        return self._last_obs

    def reset(
        self,
        *,
        seed: int | list[int] | None = None,
        options: dict[str, Any] | None = None,
    ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """Starts a run, or asks for agent resets.

        ``reset(seed=s)`` (and the first ``reset()``) builds the K envs with run seed ``s``:
        a new run whose counters start at K initial resets. A later ``reset()`` or
        ``reset(options={"reset_mask": mask})`` is an **agent reset request** for all or the
        masked envs, answered at each env's next phase end and counted as an ``agent`` reset;
        it returns the current observations.

        Returns:
            ``(obs, info)``; at a new run ``info["reset_cause"]`` is ``initial`` for every
            env and ``info["prompt"]`` holds each env's instruction.
        """
        self._check_open()
        options = dict(options or {})
        mask = options.pop("reset_mask", None)
        if options:
            raise ValueError(f"unknown reset options {sorted(options)}; accepted: reset_mask")
        if isinstance(seed, list):
            raise ValueError("one run seed for all envs: give an int (env i derives its own)")
        if seed is not None or not self._started:
            if mask is not None:
                raise ValueError("reset_mask needs a started run; call reset(seed=...) first")
            run_seed = self._seed_value if seed is None else seed_of(seed)
            super().reset(seed=run_seed)
            obs, prompts = self._native.reset(run_seed)
            self._seed_value = run_seed
            self._started = True
            self._last_obs = obs
            everyone = np.ones(self.num_envs, dtype=bool)
            info = {
                "reset": everyone.copy(),
                "_reset": everyone.copy(),
                "reset_cause": np.full(self.num_envs, "initial", dtype=object),
                "_reset_cause": everyone.copy(),
                "prompt": np.array(prompts, dtype=object),
                "_prompt": everyone.copy(),
            }
            return obs, info
        if mask is None:
            ids = np.arange(self.num_envs)
        else:
            m = np.asarray(mask)
            if m.dtype != np.bool_ or m.shape != (self.num_envs,):
                raise ValueError(
                    f"reset_mask must be a bool array of shape ({self.num_envs},), got "
                    f"{m.dtype} {m.shape}"
                )
            ids = np.flatnonzero(m)
        self.request_reset(ids)
        requested = np.zeros(self.num_envs, dtype=bool)
        requested[ids] = True
        assert self._last_obs is not None
        return self._last_obs, {"reset_requested": requested, "_reset_requested": requested.copy()}

    def render(self) -> tuple[np.ndarray, ...] | None:
        """With ``render_mode="rgb_array"``: a frame of every env's scene, ``uint8 (H, W, 3)``
        each (the task's first camera: in rgb mode the observation's own image, in state mode
        an rgb twin of the task restored from the env's state, built at the first call; it
        never changes a number). ``None`` without a render mode (Gymnasium's rule)."""
        self._check_open()
        if self.render_mode is None:
            return None
        if not self._started:
            raise RuntimeError("call reset() before render()")
        return tuple(self._native.render(i) for i in range(self.num_envs))

    def _adopt_run(self, obs: dict[str, np.ndarray], run_seed: int) -> None:
        """Takes on the envs a resumed ``Run`` rebuilt in Rust (seed ``run_seed``, now at
        ``obs``), as ``reset(seed=run_seed)`` would have."""
        gym.vector.VectorEnv.reset(self, seed=run_seed)
        self._seed_value = run_seed
        self._started = True
        self._last_obs = obs

    def request_reset(self, env_ids: Any) -> None:
        """Asks for a reset of envs ``env_ids`` at their next phase end (counted as agent
        resets). In ``NEXT_STEP`` mode, asking right after a phase ended (before the next
        ``step``) answers that phase end."""
        self._check_open()
        ids = np.asarray(env_ids).reshape(-1)
        if ids.size and (ids.dtype == np.bool_ or not np.issubdtype(ids.dtype, np.integer)):
            raise TypeError(f"env_ids must be integers, got dtype {ids.dtype}")
        self._native.request_reset([int(i) for i in ids])

    def step(
        self, actions: Any
    ) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """Steps every env once.

        Args:
            actions: ``int (num_envs,)`` for a discrete action space, ``int (num_envs, n)``
                for multi-discrete, ``float (num_envs, d)`` for a box.

        Returns:
            ``(obs, rewards float64 (num_envs,), terminated bool, truncated bool, info)``.
            ``terminated``: the phase reached its goal or a hard End; ``truncated``: it ran
            out of budget or the regime ended it (ground truth, fault). In ``NEXT_STEP`` mode
            the step after an end does not step that env: it resolves the end (reward 0) and
            returns the next phase's first observation.
        """
        self._check_open()
        if not self._started:
            raise RuntimeError("call reset() before step()")
        batch = _actions.batch(actions, self.single_action_space, self.num_envs)
        obs, rewards, terminated, truncated, raw = self._native.step(batch)
        self._last_obs = obs
        return obs, rewards, terminated, truncated, self._info(raw, terminated, truncated)

    def _info(
        self, raw: dict[str, Any], terminated: np.ndarray, truncated: np.ndarray
    ) -> dict[str, Any]:
        stepped = raw["stepped"]
        resolved = raw["resolved"]
        cause = raw["reset_cause"]
        reset = cause >= 0
        info: dict[str, Any] = {
            "success": raw["success"],
            "_success": stepped,
            "failed_action": raw["failed_action"],
            "_failed_action": stepped,
            "phase_end": terminated | truncated,
            "_phase_end": stepped,
            "goal_kind": _GOAL_KIND_NAMES[raw["goal_kind"]],
            "_goal_kind": np.ones(self.num_envs, dtype=bool),
        }
        if resolved.any():
            info["reset"] = reset
            info["_reset"] = resolved
            info["reset_cause"] = _CAUSE_NAMES[cause + 1]
            info["_reset_cause"] = reset
            info["prompt"] = np.array(raw["prompt"], dtype=object)
            info["_prompt"] = resolved
        finals = raw.get("final_obs")
        if finals:
            array = np.full(self.num_envs, None, dtype=object)
            mask = np.zeros(self.num_envs, dtype=bool)
            for i, o in finals.items():
                array[i] = o
                mask[i] = True
            info["final_obs"] = array
            info["_final_obs"] = mask
        return info

    @property
    def counters(self) -> dict[str, Any]:
        """Counters over all envs: the same fields and values as ``run.json``'s
        ``counters`` (``resets``, ``resets_by_cause``, ``env_steps``, ``phases``...)."""
        self._check_open()
        return json.loads(self._native.counters_json())

    @property
    def env_counters(self) -> list[dict[str, Any]]:
        """Per-env counters (a list of ``counters``-shaped dicts)."""
        self._check_open()
        return json.loads(self._native.env_counters_json())

    @property
    def total_steps(self) -> int:
        """Env steps over all envs in this run."""
        self._check_open()
        return int(self._native.total_steps())

    def sample_agent_actions(self) -> np.ndarray:
        """Actions drawn as the Rust ``random`` agent draws them (each env's seeded
        ``agent`` stream): stepping with them reproduces ``spp-bench run --agent random``."""
        self._check_open()
        if not self._started:
            raise RuntimeError("call reset() first")
        return self._native.sample_agent_actions()

    def privileged_states(self) -> np.ndarray:
        """Each env's privileged state, ``float32 (num_envs, D)`` (scripted agents)."""
        self._check_open()
        return self._native.privileged_states()

    def oracle_actions(self, direction: str = "forward") -> np.ndarray:
        """The task's scripted oracle's actions for the current observations, one row per env
        (as :meth:`step` takes them). The oracle reads the privileged state; its draws come
        from per-env ``oracle`` streams of the run seed, so calling it moves no other stream.
        For demonstrations and encoder pretraining data: an agent that steps with these is
        not a camera agent (``spp_bench.Run(..., privileged_agent=True)``).

        Args:
            direction: ``"forward"`` (solve the task) or ``"backward"`` (back into the
                task's start-state support: SPP, Sawyer-Peg and the line world).

        Raises:
            RuntimeError: before :meth:`reset`.
            ValueError: an unknown direction, or the task has no such oracle.
        """
        self._check_open()
        if not self._started:
            raise RuntimeError("call reset() first")
        return self._native.oracle_actions(direction)

    def close_extras(self, **kwargs: Any) -> None:
        """Releases the envs; later calls raise ``ClosedEnvironmentError``."""
        if not self._closed:
            self._native.close()
            self._closed = True
