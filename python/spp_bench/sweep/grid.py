"""Sweep grids: a TOML file or a dict expanded into grid points, each one training run.

A grid names its settings at the top level; ``task``, ``agent``, ``regime``, ``seed`` and
``obs_mode`` may be lists (axes: every combination is a point). ``[[experiment]]`` tables
override the top level, so one sweep can hold several tasks with their own splits::

    name = "spp-lite"
    task = "spp"
    splits = ["train", "pos-ood"]
    agent = "ppo"
    regime = ["periodic-10k", "ours-std"]
    seed = [1, 2, 3]
    # train_steps, eval_every, episodes, envs: the task's lite protocol when absent
    threads = 1                  # CPUs (and harness threads) per trial
    [options]                    # task options (spp-bench run --option)
    [agent_options]              # agent settings (spp-bench run --agent-option)

An agent is a Rust agent by name (``ppo``, ``random``, ``oracle``), a checkpoint folder, or
a Python trainer ``"python:<module or file.py>:<function>"`` (see ``spp_bench.sweep.Trial``).
"""

from __future__ import annotations

import hashlib
import itertools
import json
import re
import sys
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

from spp_bench import _native

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

AXES = ("task", "agent", "regime", "seed", "obs_mode")
"""Keys that may be lists: every combination of their values is one grid point."""

SETTINGS = {
    "name": str,
    "task": str,
    "splits": list,
    "agent": str,
    "regime": str,
    "seed": int,
    "obs_mode": str,
    "train_steps": int,
    "eval_every": int,
    "split_eval_every": dict,
    "episodes": int,
    "envs": int,
    "threads": int,
    "greedy": bool,
    "options": dict,
    "agent_options": dict,
    "interrupt_at_step": int,
    "experiment": list,
}
"""Every key a grid accepts, with its type (``interrupt_at_step`` is a test hook: a new
trial stops abruptly there, as a killed worker would)."""

PYTHON_AGENT = "python:"


class GridError(ValueError):
    """A grid that cannot run: an unknown key, a wrong type, an unknown task, split, agent or
    regime. The message names the grid point and the accepted values."""


@dataclass(frozen=True)
class Point:
    """One grid point: the settings of one training run."""

    task: str
    splits: tuple[str, ...]
    agent: str
    regime: str
    seed: int
    obs_mode: str = "state"
    train_steps: int | None = None
    eval_every: int | None = None
    split_eval_every: tuple[tuple[str, int], ...] = ()
    episodes: int | None = None
    envs: int | None = None
    threads: int = 1
    greedy: bool = False
    options: tuple[tuple[str, str], ...] = ()
    agent_options: tuple[tuple[str, str], ...] = ()
    interrupt_at_step: int | None = None
    run_id: str = field(default="", compare=False)

    @property
    def python_agent(self) -> bool:
        """Whether the agent is a Python trainer (``python:module:function``)."""
        return self.agent.startswith(PYTHON_AGENT)

    def label(self) -> str:
        """``task=..., agent=..., regime=..., seed=...`` for messages."""
        return f"task={self.task}, agent={self.agent}, regime={self.regime}, seed={self.seed}"

    def plan(self, out: Path) -> dict[str, Any]:
        """The run settings the native trainer takes (``spp-bench run``'s flags)."""
        return {
            "task": self.task,
            "splits": list(self.splits),
            "agent": None if self.python_agent else self.agent,
            "agent_options": [list(kv) for kv in self.agent_options],
            "regime": self.regime,
            "train_steps": self.train_steps,
            "eval_every": self.eval_every,
            "split_eval_every": [list(kv) for kv in self.split_eval_every],
            "episodes": self.episodes,
            "envs": self.envs,
            "seed": self.seed,
            "obs_mode": self.obs_mode,
            "options": [list(kv) for kv in self.options],
            "greedy": self.greedy,
            "out": str(out),
            "run_id": self.run_id,
        }

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict (Ray passes it to the trial; ``from_json`` reads it back)."""
        d = asdict(self)
        d["splits"] = list(self.splits)
        d["options"] = [list(kv) for kv in self.options]
        d["agent_options"] = [list(kv) for kv in self.agent_options]
        if self.split_eval_every:
            d["split_eval_every"] = [list(kv) for kv in self.split_eval_every]
        else:  # absent when unused, so grids written before it keep their fingerprints
            del d["split_eval_every"]
        return d

    @staticmethod
    def from_json(d: dict[str, Any]) -> Point:
        """The inverse of ``to_json``."""
        d = dict(d)
        d["splits"] = tuple(d["splits"])
        d["options"] = tuple(tuple(kv) for kv in d["options"])
        d["agent_options"] = tuple(tuple(kv) for kv in d["agent_options"])
        d["split_eval_every"] = tuple(tuple(kv) for kv in d.get("split_eval_every", ()))
        return Point(**d)


@dataclass(frozen=True)
class Grid:
    """A parsed grid: its name, its settings as given, and its points in order."""

    name: str
    spec: dict[str, Any]
    points: tuple[Point, ...]
    base: Path = field(default=Path("."), compare=False)

    def fingerprint(self) -> str:
        """A hash of the points' settings: two grids with equal fingerprints run the same."""
        text = json.dumps([p.to_json() for p in self.points], sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


def _check_types(table: dict[str, Any], where: str) -> None:
    for key, value in table.items():
        if key not in SETTINGS:
            raise GridError(
                f"{where}: unknown key {key!r}; accepted: {', '.join(sorted(SETTINGS))}"
            )
        want = SETTINGS[key]
        values = value if key in AXES and isinstance(value, list) else [value]
        if key in AXES and isinstance(value, list) and not value:
            raise GridError(f"{where}: {key} is an empty list; give at least one value")
        for v in values:
            ok = isinstance(v, want) and not (want is int and isinstance(v, bool))
            if not ok:
                raise GridError(
                    f"{where}: {key} = {v!r} is {type(v).__name__}; expected {want.__name__}"
                    + (" or a list of them" if key in AXES else "")
                )
    if "splits" in table:
        splits = table["splits"]
        if not splits or not all(isinstance(s, str) for s in splits):
            raise GridError(f"{where}: splits must be a non-empty list of split names")
        try:
            _native.check_splits(list(splits))
        except ValueError as e:
            raise GridError(f"{where}: {e}") from None
    for key in ("options", "agent_options"):
        for k, v in table.get(key, {}).items():
            if isinstance(v, dict | list):
                raise GridError(f"{where}: {key}.{k} = {v!r}; values are scalars")


def _text(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    return str(v)


def _run_id(p: Point) -> str:
    agent = p.agent
    if p.python_agent:  # python:<module or file.py>:<function>: the module's last name
        module, _, func = agent[len(PYTHON_AGENT) :].rpartition(":")
        stem = module.rsplit("/", 1)[-1].removesuffix(".py").rsplit(".", 1)[-1]
        agent = stem if func == "train" else f"{stem}-{func}"
    agent = re.sub(r"[^A-Za-z0-9+_-]+", "_", agent.rstrip("/").rsplit("/", 1)[-1]).strip("_")
    mode = "" if p.obs_mode == "state" else f"-{p.obs_mode}"
    return f"{p.task}-{agent or 'agent'}-{p.regime}{mode}-s{p.seed}"


def _split_intervals(table: dict[str, Any], where: str) -> tuple[tuple[str, int], ...]:
    """``split_eval_every``'s table as sorted pairs; each value a positive whole number."""
    out = []
    for split, steps in table.items():
        if isinstance(steps, bool) or not isinstance(steps, int) or steps <= 0:
            raise GridError(
                f"{where}: split_eval_every.{split} = {steps!r}; accepted: a positive whole "
                "number of env steps (a multiple of eval_every)"
            )
        out.append((str(split), steps))
    return tuple(sorted(out))


def expand(spec: dict[str, Any], base: Path | None = None) -> Grid:
    """The grid points of ``spec`` (a grid as a dict), in order, with unique run ids.

    Raises:
        GridError: an unknown key, a wrong type, a missing ``task``/``splits``/``regime``.
    """
    if not isinstance(spec, dict):
        raise GridError(f"a grid is a table (dict), got {type(spec).__name__}")
    _check_types(spec, "grid")
    experiments = spec.get("experiment", [{}])
    top = {k: v for k, v in spec.items() if k != "experiment"}
    points: list[Point] = []
    for i, exp in enumerate(experiments):
        where = f"experiment {i + 1}" if "experiment" in spec else "grid"
        if not isinstance(exp, dict):
            raise GridError(f"{where}: an experiment is a table, got {exp!r}")
        if "experiment" in exp or "name" in exp:
            raise GridError(f"{where}: `experiment` and `name` belong to the top level")
        _check_types(exp, where)
        merged = {**top, **exp}
        for key in ("task", "splits", "regime"):
            if key not in merged:
                raise GridError(f"{where}: `{key}` is missing")
        axes = {a: merged.get(a) for a in AXES}
        axes["agent"] = axes["agent"] or "ppo"
        axes["seed"] = 0 if axes["seed"] is None else axes["seed"]
        axes["obs_mode"] = axes["obs_mode"] or "state"
        lists = {a: v if isinstance(v, list) else [v] for a, v in axes.items()}
        for combo in itertools.product(*(lists[a] for a in AXES)):
            values = dict(zip(AXES, combo, strict=True))
            points.append(
                Point(
                    task=values["task"],
                    splits=tuple(merged["splits"]),
                    agent=values["agent"],
                    regime=values["regime"],
                    seed=values["seed"],
                    obs_mode=values["obs_mode"],
                    train_steps=merged.get("train_steps"),
                    eval_every=merged.get("eval_every"),
                    split_eval_every=_split_intervals(merged.get("split_eval_every", {}), where),
                    episodes=merged.get("episodes"),
                    envs=merged.get("envs"),
                    threads=merged.get("threads", 1),
                    greedy=merged.get("greedy", False),
                    options=tuple(
                        sorted((k, _text(v)) for k, v in merged.get("options", {}).items())
                    ),
                    agent_options=tuple(
                        sorted((k, _text(v)) for k, v in merged.get("agent_options", {}).items())
                    ),
                    interrupt_at_step=merged.get("interrupt_at_step"),
                )
            )
    seen: dict[str, int] = {}
    named = []
    for p in points:
        if p in seen:
            raise GridError(f"grid point {p.label()} appears twice")
        seen[p] = 1
        rid = _run_id(p)
        if rid in {q.run_id for q in named}:
            n = 2
            while f"{rid}-{n}" in {q.run_id for q in named}:
                n += 1
            rid = f"{rid}-{n}"
        named.append(replace(p, run_id=rid))
    for p in named:
        if p.threads < 1 or (p.train_steps is not None and p.train_steps < 0):
            raise GridError(f"grid point {p.label()}: threads >= 1 and train_steps >= 0")
    name = str(spec.get("name") or "sweep")
    return Grid(name=name, spec=spec, points=tuple(named), base=base or Path("."))


def load(path: str | Path) -> Grid:
    """Reads and expands a grid file (TOML).

    Raises:
        GridError: the file is not TOML or not a valid grid (the message names the file).
    """
    path = Path(path)
    try:
        spec = tomllib.loads(path.read_text())
    except OSError as e:
        raise GridError(f"{path}: {e.strerror}") from e
    except tomllib.TOMLDecodeError as e:
        raise GridError(f"{path}: not TOML: {e}") from e
    try:
        return expand(spec, base=path.parent.resolve())
    except GridError as e:
        raise GridError(f"{path}: {e}") from e
