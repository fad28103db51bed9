"""Stable-Baselines3's A2C and PPO learn through svc_client.sb3.SvcVecEnv (label: learning).

The task: 12 x 12 paper maps, walls as bumps (a wall ends nothing, so only cleaning pays),
100-step episodes, a 5 x 5 window of cell kinds (view_radius 2, one frame), one-hot through
svc_client.sb3.OneHotCells. Each learner trains on 16 copies (one request a step) from
fixed seeds, then plays one episode on each of 64 held-out maps (seeds 900000 + i, never
trained on); the random walk (uniform over the four moves) plays the same maps in the same
test, and the learner must clean clearly more of the dirt.

Measured once on three training seeds (1, 2, 3; random walk 0.314 on these maps):
A2C 16,000 steps: dirt_cleaned 0.714, 0.707, 0.642 (spread 0.07) -> bar random + 0.20;
PPO 24,576 steps: 0.729, 0.716, 0.735 (spread 0.02) -> bar random + 0.25.
A greedy rule (step onto adjacent dirt, else a random move) cleans 0.668 here.
"""

from __future__ import annotations

import time
import unittest

import numpy as np

try:
    import torch
    from stable_baselines3 import A2C, PPO
    from svc_client.sb3 import OneHotCells, SvcVecEnv
    _MISSING = ""
except ImportError as exc:  # pragma: no cover - depends on the machine
    _MISSING = str(exc)

from svc_client import SvcVectorEnv

from svc_testing import ModuleServer

SERVER = ModuleServer()
tearDownModule = SERVER.stop
TASK = dict(height=12, width=12, max_steps=100, collision="bump", view_radius=2, frames=1,
            observation="cells")
HELD_OUT_SEED, HELD_OUT_MAPS = 900_000, 64
RANDOM_WALK: dict = {}


def setUpModule() -> None:
    if _MISSING:
        raise unittest.SkipTest(f"Stable-Baselines3 with PyTorch is not importable ({_MISSING}): "
                                "put ../shared/vendor/stable-baselines3-2.4.1 and "
                                "../shared/vendor/gymnasium-1.3.0 on PYTHONPATH and install "
                                "python3-torch (scripts/install-deps.sh)")
    torch.set_num_threads(1)
    SERVER.start()
    walker = np.random.default_rng(HELD_OUT_SEED)
    RANDOM_WALK["dirt_cleaned"] = held_out(lambda obs: walker.integers(0, 4, obs.shape[0]))


def held_out(policy) -> float:
    """Mean dirt_cleaned of one episode on each held-out map (copy i: seed 900000 + i)."""
    with SvcVectorEnv(SERVER.address, HELD_OUT_MAPS, seed=HELD_OUT_SEED,
                      autoreset_mode="same_step", **TASK) as envs:
        obs, _ = envs.reset(seed=HELD_OUT_SEED)
        first: dict = {}
        while len(first) < HELD_OUT_MAPS:
            obs, _, terminated, truncated, infos = envs.step(policy(obs))
            for i in np.flatnonzero(terminated | truncated).tolist():
                first.setdefault(i, float(infos["final_info"]["dirt_cleaned"][i]))
    return float(np.mean(list(first.values())))


class LearningTest(unittest.TestCase):
    def check_learns(self, make, steps: int, margin: float) -> None:
        venv = SvcVecEnv(SERVER.address, 16, seed=1000, **TASK)
        try:
            model = make(venv)
            start = time.monotonic()
            model.learn(steps)
            seconds = time.monotonic() - start
        finally:
            venv.close()
        learned = held_out(lambda obs: model.predict(obs, deterministic=False)[0])
        random = RANDOM_WALK["dirt_cleaned"]
        print(f"\n{type(model).__name__} {steps} steps in {seconds:.1f} s "
              f"({steps / seconds:.0f} steps/s): held-out dirt_cleaned {learned:.3f}, "
              f"random walk {random:.3f}", flush=True)
        self.assertGreaterEqual(learned, random + margin)

    def test_a2c_cleans_clearly_more_than_the_random_walk(self) -> None:
        self.check_learns(lambda venv: A2C(
            "MlpPolicy", venv, learning_rate=2e-3, gamma=0.9, ent_coef=0.01, seed=1,
            device="cpu", policy_kwargs=dict(features_extractor_class=OneHotCells)),
            16_000, 0.20)

    def test_ppo_cleans_clearly_more_than_the_random_walk(self) -> None:
        self.check_learns(lambda venv: PPO(
            "MlpPolicy", venv, learning_rate=2.5e-3, gamma=0.9, n_steps=64, batch_size=256,
            n_epochs=4, seed=1, device="cpu",
            policy_kwargs=dict(features_extractor_class=OneHotCells)),
            24_576, 0.25)


if __name__ == "__main__":
    unittest.main()
