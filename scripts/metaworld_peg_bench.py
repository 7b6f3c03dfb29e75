"""Meta-World's peg-insert-side (MuJoCo) on this machine, for the side-by-side comparison in the
docs/speed.md: state steps/s, reset time, and steps/s with two 84x84 renders per step
(Meta-World's corner and gripperPOV cameras).

    python3 -m venv /tmp/mw && /tmp/mw/bin/pip install metaworld==3.1.1 packaging
    apt-get install -y libosmesa6          # CPU OpenGL for the rgb figure
    /tmp/mw/bin/python scripts/metaworld_peg_bench.py state
    MUJOCO_GL=osmesa PYOPENGL_PLATFORM=osmesa /tmp/mw/bin/python scripts/metaworld_peg_bench.py rgb
"""
import sys
import time

import gymnasium as gym
import metaworld
import numpy as np

mode = sys.argv[1] if len(sys.argv) > 1 else "state"
name = next(n for n in metaworld.ML1.ENV_NAMES if "peg-insert" in n)
env = gym.make("Meta-World/MT1", env_name=name)
env.reset(seed=0)
renderer = None
if mode == "rgb":
    import mujoco

    renderer = mujoco.Renderer(env.unwrapped.model, 84, 84)
rng = np.random.default_rng(0)
n = 20000 if mode == "state" else 500
reset_time = 0.0
start = time.perf_counter()
for _ in range(n):
    _, _, term, trunc, _ = env.step(rng.uniform(-1, 1, 4).astype(np.float32))
    if renderer is not None:
        for camera in ["corner", "gripperPOV"]:
            renderer.update_scene(env.unwrapped.data, camera=camera)
            renderer.render()
    if term or trunc:
        t0 = time.perf_counter()
        env.reset()
        reset_time += time.perf_counter() - t0
elapsed = time.perf_counter() - start - reset_time
print(f"{name}, {mode}: {n / elapsed:.0f} env steps/s")
resets = 300
start = time.perf_counter()
for _ in range(resets):
    env.reset()
print(f"reset: {(time.perf_counter() - start) / resets * 1e3:.2f} ms")
