"""RLlib's new API stack trains on a registered id as it is: PPO over
``gym.make_vec(id, vectorization_mode="vector_entry_point")`` (our Rust vector env) with RLlib's
own ``FlattenObservations`` connector. RLlib pins gymnasium 1.2.2, so it runs in its own process
with ``scripts/python-venv``'s RLlib folder first on the path."""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import spp_bench

RLLIB = Path(sys.prefix) / "rllib"

# pytest-xdist (scripts/test-all runs `-n auto --dist loadgroup`): every test that starts a Ray
# cluster runs on one worker, one after another, never two clusters at once.
pytestmark = pytest.mark.xdist_group("ray")

SCRIPT = """
import json, gymnasium as gym, ray, spp_bench
from ray.rllib.algorithms.ppo import PPOConfig
from ray.rllib.connectors.env_to_module import FlattenObservations
ray.init(num_cpus=1, include_dashboard=False, log_to_driver=False)
config = (
    PPOConfig()
    .environment("spp_bench/Line-v1", env_config={"regime": "episodic"})
    .env_runners(num_env_runners=0, num_envs_per_env_runner=2,
                 gym_env_vectorize_mode="vector_entry_point",
                 env_to_module_connector=lambda env, spaces=None, device=None: (
                     FlattenObservations()))
    .training(train_batch_size_per_learner=256, minibatch_size=64, num_epochs=2)
)
algo = config.build_algo()
steps = [algo.train()["env_runners"]["num_env_steps_sampled_lifetime"] for _ in range(2)]
envs = algo.env_runner.env.unwrapped
print(json.dumps({"ray": ray.__version__, "gymnasium": gym.__version__, "steps": steps,
                  "env": type(envs).__module__ + "." + type(envs).__name__,
                  "counters": envs.counters}))
algo.stop()
"""


def test_rllib_new_api_stack_ppo_trains_on_a_registered_id() -> None:
    if not (RLLIB / ".complete").exists():
        pytest.skip(
            f"RLlib's dependencies are not in {RLLIB} (scripts/python-venv puts them there)"
        )
    if importlib.util.find_spec("ray") is None:
        pytest.skip("needs ray (scripts/python-venv)")
    package = str(Path(spp_bench.__file__).resolve().parent.parent)
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(RLLIB), package]))
    done = subprocess.run(
        [sys.executable, "-c", SCRIPT], capture_output=True, text=True, env=env, timeout=600
    )
    assert done.returncode == 0, done.stderr[-3000:]
    result = json.loads(done.stdout.strip().splitlines()[-1])
    assert result["gymnasium"] == "1.2.2"
    assert result["steps"][-1] >= 512 and result["steps"][0] < result["steps"][-1]
    assert result["env"] == "spp_bench.vector.VectorEnv"  # our vector env, stepped in Rust
    assert result["counters"]["resets_by_cause"]["initial"] == 2
