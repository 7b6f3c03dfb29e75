"""Oracle demonstrations as Minari datasets, read back with the real library: Minari loads
what we wrote, its ``recover_environment()`` rebuilds our env, replaying an episode's actions
from its recorded seed reproduces its observations exactly, the same command gives the same
data, bad input is refused by name, and behaviour cloning on forward demos beats random."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

minari = pytest.importorskip("minari", reason="the dataset tests need minari (spp_bench[datasets])")

from spp_bench import datasets  # noqa: E402
from spp_bench.datasets import episode_seeds, make_dataset  # noqa: E402


@pytest.fixture
def minari_root(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A private Minari datasets folder for the test."""
    root = tmp_path / "minari"
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(root))
    return root


def _replays_exactly(dataset) -> None:
    env = dataset.recover_environment()
    for episode, seed in zip(dataset.iterate_episodes(), episode_seeds(dataset), strict=True):
        obs, _ = env.reset(seed=seed)
        for key, value in obs.items():
            np.testing.assert_array_equal(value, episode.observations[key][0], err_msg=key)
        for t, action in enumerate(episode.actions):
            obs, reward, terminated, truncated, _ = env.step(action)
            for key, value in obs.items():
                np.testing.assert_array_equal(value, episode.observations[key][t + 1])
            assert reward == episode.rewards[t]
            assert terminated == episode.terminations[t]
            assert truncated == episode.truncations[t]
        assert terminated or truncated, "an episode is one whole phase"
    env.close()


@pytest.mark.parametrize(
    ("task", "direction", "obs_mode", "episodes"),
    [
        ("spp", "forward", "state", 3),
        ("spp", "backward", "state", 3),
        ("sawyer-peg", "forward", "state", 3),
        ("sawyer-peg", "backward", "state", 3),
        ("sawyer-peg", "backward", "rgb", 1),
        ("spp", "forward", "rgb", 1),
    ],
)
def test_demos_load_in_minari_and_replay_exactly(
    minari_root: Path, task: str, direction: str, obs_mode: str, episodes: int
) -> None:
    _, summary = make_dataset(
        task, episodes=episodes, direction=direction, obs_mode=obs_mode, seed=3
    )
    assert summary.successes == episodes, summary
    dataset = minari.load_dataset(summary.dataset_id)
    assert dataset.total_episodes == episodes
    assert episode_seeds(dataset) == [3 * datasets.SEED_STRIDE + k for k in range(episodes)]
    spec = dataset.recover_environment().spec
    assert spec.kwargs["start"] == ("solved" if direction == "backward" else "reset")
    assert spec.kwargs["obs_mode"] == obs_mode
    for episode in dataset.iterate_episodes():
        assert episode.infos["success"][-1] and episode.terminations[-1]
        if obs_mode == "rgb":
            frames = [v for k, v in episode.observations.items() if v.ndim == 4]
            assert frames and all(f.dtype == np.uint8 for f in frames), "lossless uint8 frames"
    _replays_exactly(dataset)


def test_a_backward_episode_starts_solved_and_ends_at_a_start_state(minari_root: Path) -> None:
    _, summary = make_dataset("spp", episodes=2, direction="backward", seed=1)
    dataset = minari.load_dataset(summary.dataset_id)
    env = dataset.recover_environment()
    env.reset(seed=episode_seeds(dataset)[0])
    scripted = env.unwrapped.counters["scripted"]
    assert scripted["solved_starts"] == 1 and scripted["solve_steps"] > 0
    goal_kinds = next(dataset.iterate_episodes()).observations["goal_kind"]
    assert set(goal_kinds.tolist()) == {2}, "the backward goal throughout"


def test_the_same_command_gives_the_same_dataset(tmp_path: Path, monkeypatch) -> None:
    data, files = [], []
    for name in ("a", "b"):
        monkeypatch.setenv("MINARI_DATASETS_PATH", str(tmp_path / name))
        _, summary = make_dataset("sawyer-peg", episodes=3, direction="backward", seed=5)
        data.append(list(minari.load_dataset(summary.dataset_id).iterate_episodes()))
        root = tmp_path / name
        files.append({str(p.relative_to(root)): p.read_bytes() for p in root.rglob("*.*")})
    assert files[0] == files[1], "the same bytes, file for file (HDF5 and metadata)"
    for x, y in zip(*data, strict=True):
        for key in x.observations:
            np.testing.assert_array_equal(x.observations[key], y.observations[key])
        for field in ("actions", "rewards", "terminations", "truncations"):
            np.testing.assert_array_equal(getattr(x, field), getattr(y, field))


def test_bad_input_is_refused_by_name_and_nothing_is_left(minari_root: Path) -> None:
    with pytest.raises(ValueError, match="direction 'sideways'; accepted: forward, backward"):
        make_dataset("line", episodes=1, direction="sideways")
    with pytest.raises(ValueError, match="task 'spq'; accepted:"):
        make_dataset("spq", episodes=1)
    with pytest.raises(ValueError, match="split 'nope' of task 'line'; accepted:"):
        make_dataset("line", "nope", episodes=1)
    with pytest.raises(ValueError, match="episodes 0"):
        make_dataset("line", episodes=0)
    with pytest.raises(ValueError, match="no backward oracle|has none"):
        make_dataset("objectnav", episodes=1, direction="backward")
    assert not minari_root.exists() or not any(p for p in minari_root.rglob("*") if p.is_file()), (
        "a refused dataset wrote files"
    )
    _, summary = make_dataset("line", episodes=2)
    with pytest.raises(FileExistsError, match="exists"):
        make_dataset("line", episodes=2)
    assert minari.load_dataset(summary.dataset_id).total_episodes == 2, "left as it was"
    hidden = [p.name for p in minari_root.iterdir() if p.name.startswith(".")]
    assert hidden == [], f"private folders left behind: {hidden}"


def test_the_command_line_prints_a_summary(minari_root: Path, capsys) -> None:
    code = datasets.main(["--task", "line", "--episodes", "4", "--direction", "backward"])
    assert code == 0
    out = capsys.readouterr().out
    assert '"dataset_id": "spp_bench/line/train-backward-state-v1"' in out
    assert '"episodes": 4' in out
    assert datasets.main(["--task", "line", "--option", "slip"]) == 2


def test_behaviour_cloning_on_forward_demos_beats_random(minari_root: Path) -> None:
    torch = pytest.importorskip("torch", reason="the behaviour-cloning smoke test uses torch")
    _, summary = make_dataset("line", episodes=40, seed=0)
    dataset = minari.load_dataset(summary.dataset_id)
    xs, ys = [], []
    for episode in dataset.iterate_episodes():
        xs.append(episode.observations["state"][:-1])
        ys.append(episode.actions)
    x = torch.tensor(np.concatenate(xs), dtype=torch.float32)
    y = torch.tensor(np.concatenate(ys), dtype=torch.int64)
    torch.manual_seed(0)
    policy = torch.nn.Sequential(
        torch.nn.Linear(x.shape[1], 32), torch.nn.Tanh(), torch.nn.Linear(32, 3)
    )
    opt = torch.optim.Adam(policy.parameters(), lr=1e-2)
    for _ in range(300):
        loss = torch.nn.functional.cross_entropy(policy(x), y)
        opt.zero_grad()
        loss.backward()
        opt.step()

    def success(act) -> float:
        env = datasets.demo_env("line")
        wins = 0
        for k in range(20):
            obs, _ = env.reset(seed=10_000 + k)
            while True:
                obs, _, terminated, truncated, info = env.step(act(obs, k))
                if terminated or truncated:
                    wins += int(info["success"])
                    break
        env.close()
        return wins / 20

    rng = np.random.default_rng(0)

    def cloned(obs, _k):
        with torch.no_grad():
            return int(policy(torch.tensor(obs["state"][None], dtype=torch.float32)).argmax())

    bc, random = success(cloned), success(lambda _obs, _k: int(rng.integers(0, 3)))
    assert bc >= random + 0.3, f"behaviour cloning {bc} vs random {random}"
