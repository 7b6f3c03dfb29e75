"""Demonstrations as Minari datasets: a task's scripted forward or backward oracle driven
through the Gymnasium env, one episode a phase, written with Minari's own writer.

Make one (``spp-bench-demos`` is this module's command line)::

    spp-bench-demos --task spp --split train --episodes 200 --direction forward --obs-mode state

and load it as any Minari dataset::

    import minari
    import spp_bench  # registers the env ids recover_environment() rebuilds

    dataset = minari.load_dataset("spp_bench/spp/train-forward-state-v2")
    for episode in dataset.iterate_episodes():
        episode.observations["state"], episode.actions, episode.rewards
    env = dataset.recover_environment()  # the same task, split, options and episode start

Episode ``k`` of a dataset made with seed ``s`` is the first phase of the run
``env.reset(seed=s * 2**32 + k)`` (stored as the episode's ``seed``); stepping the recovered env
with the episode's actions from there reproduces its observations exactly. A forward episode
starts at the reset's start state with the task goal; a backward episode starts where the
task's forward oracle solved the task (the env's ``start="solved"``) with the backward goal,
and succeeds by the task's own start-state test. Images are stored losslessly (no JPEG).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
import tempfile
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

import spp_bench

DIRECTIONS = ("forward", "backward")
"""Which oracle a dataset records: the task's forward one or its way back."""

SEED_STRIDE = 2**32
"""Episode ``k`` of seed ``s`` is the run seed ``s * SEED_STRIDE + k``."""

_STARTS = {"forward": "reset", "backward": "solved"}


@dataclass(frozen=True)
class DemoSummary:
    """What a collection did: its episodes, how many succeeded, its steps and speed."""

    dataset_id: str
    episodes: int
    successes: int
    steps: int
    seconds: float

    @property
    def success_rate(self) -> float:
        """Fraction of episodes whose phase reached its goal (forward: the task; backward:
        the task's start-state test)."""
        return self.successes / self.episodes if self.episodes else 0.0

    @property
    def episodes_per_second(self) -> float:
        """Collection throughput (env steps, oracle calls and recording; not the writing)."""
        return self.episodes / self.seconds if self.seconds > 0 else 0.0


def _gym_id(task: str) -> str:
    ids = {name: gym_id for gym_id, name in spp_bench.env_ids().items()}
    if task not in ids:
        raise ValueError(f"task {task!r}; accepted: {', '.join(sorted(ids))}")
    return ids[task]


def _task_record(task: str) -> dict[str, Any]:
    return next(t for t in spp_bench.tasks() if t["name"] == task)


def default_dataset_id(task: str, split: str, direction: str, obs_mode: str) -> str:
    """``spp_bench/<task>/<split>-<direction>-<obs mode>-v<task version>``: the dataset's
    version is its task's, so a new task version makes a new dataset id."""
    version = _task_record(task)["id"].rsplit("-v", 1)[1]
    return f"spp_bench/{task}/{split}-{direction}-{obs_mode}-v{version}"


def demo_env(
    task: str,
    split: str | None = None,
    direction: str = "forward",
    obs_mode: str = "state",
    options: dict[str, Any] | None = None,
) -> gym.Env:
    """The Gymnasium env a dataset is collected in (and ``recover_environment()`` rebuilds):
    the ``episodic`` regime on ``split`` (default: the task's training split), episodes
    starting at the reset (``forward``) or from the solved task (``backward``), one thread."""
    if direction not in DIRECTIONS:
        raise ValueError(f"direction {direction!r}; accepted: {', '.join(DIRECTIONS)}")
    gym_id = _gym_id(task)
    splits = [s["name"] for s in _task_record(task)["splits"]]
    if split is not None and split not in splits:
        raise ValueError(f"split {split!r} of task {task!r}; accepted: {', '.join(splits)}")
    kwargs: dict[str, Any] = dict(
        regime="episodic", obs_mode=obs_mode, start=_STARTS[direction], threads=1
    )
    if split is not None:
        kwargs["split"] = split
    if options:
        kwargs["options"] = {str(k): str(v) for k, v in options.items()}
    return gym.make(gym_id, **kwargs)


def _stack(items: list[dict[str, Any]]) -> dict[str, np.ndarray]:
    return {k: np.stack([np.asarray(x[k]) for x in items]) for k in items[0]}


def collect_episode(env: gym.Env, seed: int, direction: str) -> tuple[dict[str, Any], bool]:
    """One episode: ``env.reset(seed=seed)``, then the oracle's actions until the phase
    ends. Returns the episode's arrays (``observations`` one longer than ``actions``) and
    whether it succeeded."""
    vec = env.unwrapped.vector_env  # type: ignore[attr-defined]
    obs, _ = env.reset(seed=seed)
    observations, actions, rewards, terminations, truncations = [obs], [], [], [], []
    infos: dict[str, list[bool]] = {"success": [False], "failed_action": [False]}
    success = False
    while True:
        action = vec.oracle_actions(direction)[0]
        obs, reward, terminated, truncated, info = env.step(action)
        observations.append(obs)
        actions.append(np.asarray(action))
        rewards.append(float(reward))
        terminations.append(bool(terminated))
        truncations.append(bool(truncated))
        success = bool(info.get("success", False))
        infos["success"].append(success)
        infos["failed_action"].append(bool(info.get("failed_action", False)))
        if terminated or truncated:
            break
    episode = dict(
        seed=seed,
        observations=_stack(observations),
        actions=np.stack(actions),
        rewards=np.asarray(rewards, dtype=np.float64),
        terminations=np.asarray(terminations),
        truncations=np.asarray(truncations),
        infos={k: np.asarray(v) for k, v in infos.items()},
    )
    return episode, success


def _check_counts(episodes: int, seed: int) -> None:
    if isinstance(episodes, bool) or not isinstance(episodes, int) or not 1 <= episodes:
        raise ValueError(f"episodes {episodes!r}; accepted: an integer >= 1")
    if episodes > SEED_STRIDE:
        raise ValueError(f"episodes {episodes}; accepted: at most {SEED_STRIDE}")
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < SEED_STRIDE:
        raise ValueError(f"seed {seed!r}; accepted: an integer in 0..{SEED_STRIDE - 1}")


def _minari() -> Any:
    try:
        import minari
        import minari.namespace
    except ImportError as e:  # pragma: no cover - the message is the point
        raise ImportError(
            "spp_bench.datasets writes Minari datasets: pip install 'spp_bench[datasets]' "
            "(minari with h5py)"
        ) from e
    return minari


def make_dataset(
    task: str,
    split: str | None = None,
    episodes: int = 200,
    direction: str = "forward",
    obs_mode: str = "state",
    seed: int = 0,
    options: dict[str, Any] | None = None,
    dataset_id: str | None = None,
) -> tuple[Any, DemoSummary]:
    """Collects ``episodes`` oracle episodes and writes them as the Minari dataset
    ``dataset_id`` (default :func:`default_dataset_id`) under Minari's datasets folder
    (``MINARI_DATASETS_PATH``, else ``~/.minari/datasets``). The dataset appears whole or not at
    all: it is written in a private folder beside its place and moved there at the end; an
    existing dataset of that id is never overwritten.

    Returns:
        ``(MinariDataset, DemoSummary)``.
    """
    minari = _minari()
    _check_counts(episodes, seed)
    env = demo_env(task, split, direction, obs_mode, options)
    split_name = split or _train_split(task)
    dataset_id = dataset_id or default_dataset_id(task, split_name, direction, obs_mode)
    root = Path(minari.storage.get_dataset_path())
    final = root / dataset_id
    if final.exists():
        raise FileExistsError(
            f"dataset {dataset_id} exists at {final}; give another dataset_id (or remove it "
            "with minari.delete_dataset)"
        )
    started = time.perf_counter()
    buffers, successes, steps = [], 0, 0
    for k in range(episodes):
        episode, success = collect_episode(env, seed * SEED_STRIDE + k, direction)
        successes += int(success)
        steps += len(episode["rewards"])
        buffers.append(minari.data_collector.EpisodeBuffer(id=k, **episode))
    seconds = time.perf_counter() - started
    summary = DemoSummary(dataset_id, episodes, successes, steps, seconds)
    dataset = _write_whole(minari, root, dataset_id, buffers, env, summary, direction)
    env.close()
    return dataset, summary


def _train_split(task: str) -> str:
    return next(s["name"] for s in _task_record(task)["splits"] if s["role"] == "train")


def _write_whole(
    minari: Any,
    root: Path,
    dataset_id: str,
    buffers: list[Any],
    env: gym.Env,
    summary: DemoSummary,
    direction: str,
) -> Any:
    """Writes the dataset in a private folder under ``root`` and renames it into place."""
    private = Path(tempfile.mkdtemp(prefix=".spp-bench-partial-", dir=root))
    saved = os.environ.get("MINARI_DATASETS_PATH")
    try:
        os.environ["MINARI_DATASETS_PATH"] = str(private)
        minari.create_dataset_from_buffers(
            dataset_id=dataset_id,
            buffer=buffers,
            env=env,
            algorithm_name=f"spp-bench scripted {direction} oracle",
            code_permalink="https://example.invalid/spp-bench",
            author="spp-bench",
            description=(
                f"{summary.episodes} {direction} demonstrations of the scripted oracle "
                f"({summary.successes} successful); episode k is the first phase of the run "
                f"reset(seed=episode seed). Made by spp-bench {spp_bench.__version__}."
            ),
            requirements=[f"spp_bench=={spp_bench.__version__}"],
            jpeg_encoding=False,
        )
        os.environ["MINARI_DATASETS_PATH"] = str(root)
        namespace = dataset_id.rsplit("/", 1)[0] if "/" in dataset_id else None
        if namespace and namespace not in minari.namespace.list_local_namespaces():
            minari.namespace.create_namespace(namespace, description="spp-bench demonstrations")
        (root / dataset_id).parent.mkdir(parents=True, exist_ok=True)
        os.rename(private / dataset_id, root / dataset_id)
    finally:
        if saved is None:
            os.environ.pop("MINARI_DATASETS_PATH", None)
        else:
            os.environ["MINARI_DATASETS_PATH"] = saved
        shutil.rmtree(private, ignore_errors=True)
    return minari.MinariDataset(root / dataset_id / "data")


def episode_seeds(dataset: Any) -> list[int]:
    """Each episode's run seed, in episode order (Minari keeps them in its episode metadata)."""
    return [int(m["seed"]) for m in dataset.storage.get_episode_metadata(dataset.episode_indices)]


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="spp-bench-demos",
        description="Scripted-oracle demonstrations of an spp-bench task as a Minari dataset.",
    )
    p.add_argument("--task", required=True, help="spp, sawyer-peg, objectnav (forward) or line")
    p.add_argument("--split", default=None, help="default: the task's training split")
    p.add_argument("--episodes", type=int, default=200)
    p.add_argument("--direction", choices=DIRECTIONS, default="forward")
    p.add_argument("--obs-mode", choices=("state", "rgb"), default="state")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--option", action="append", default=[], metavar="KEY=VALUE")
    p.add_argument("--dataset-id", default=None, help="default: spp_bench/<task>/<split>-...")
    p.add_argument(
        "--datasets-path", default=None, help="Minari's datasets folder (MINARI_DATASETS_PATH)"
    )
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """``spp-bench-demos``: makes one dataset and prints its summary as JSON."""
    args = _parser().parse_args(argv)
    options = {}
    for item in args.option:
        key, sep, value = item.partition("=")
        if not sep:
            print(f"--option {item!r}; accepted: KEY=VALUE", file=sys.stderr)
            return 2
        options[key] = value
    if args.datasets_path:
        os.environ["MINARI_DATASETS_PATH"] = args.datasets_path
    try:
        _, summary = make_dataset(
            args.task,
            args.split,
            args.episodes,
            args.direction,
            args.obs_mode,
            args.seed,
            options,
            args.dataset_id,
        )
    except (ValueError, FileExistsError) as e:
        print(f"spp-bench-demos: {e}", file=sys.stderr)
        return 2
    out = asdict(summary)
    out["success_rate"] = summary.success_rate
    out["episodes_per_second"] = summary.episodes_per_second
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
