"""svc_client.sb3.SvcVecEnv with Stable-Baselines3: its VecEnv conventions, checked against
SB3's own DummyVecEnv of single SvcEnvs, and SB3's wrappers and tools running through it.

Stable-Baselines3 and Gymnasium are not Debian packages: CTest puts the vendored copies
(../shared/vendor/stable-baselines3-2.4.1, gymnasium-1.3.0) on PYTHONPATH when they exist
beside the checkout, and this module is skipped with that message when they do not. PyTorch
is Debian's python3-torch. The training tests are in test_sb3_learning.py.
"""

from __future__ import annotations

import os
import subprocess
import sys
import unittest
import warnings

import numpy as np

try:
    import torch
    from stable_baselines3 import A2C
    from stable_baselines3.common.evaluation import evaluate_policy
    from stable_baselines3.common.monitor import Monitor
    from stable_baselines3.common.utils import obs_as_tensor
    from stable_baselines3.common.vec_env import (DummyVecEnv, VecCheckNan, VecEnv,
                                                  VecFrameStack, VecMonitor, VecNormalize)
    from svc_client.sb3 import SvcVecEnv
    _MISSING = ""
except ImportError as exc:  # pragma: no cover - depends on the machine
    _MISSING = str(exc)

from svc_client import SvcEnv

from svc_testing import SPEC_INFO_KEYS, ModuleServer

SERVER = ModuleServer()
tearDownModule = SERVER.stop
# Bump walls and short episodes: several end (truncated) within a test, some by STOP
# (terminated).
SMALL = dict(height=10, width=10, max_steps=12, collision="bump")
N = 4


def setUpModule() -> None:
    if _MISSING:
        raise unittest.SkipTest(f"Stable-Baselines3 with PyTorch is not importable ({_MISSING}): "
                                "put ../shared/vendor/stable-baselines3-2.4.1 and "
                                "../shared/vendor/gymnasium-1.3.0 on PYTHONPATH and install "
                                "python3-torch (scripts/install-deps.sh)")
    SERVER.start()


def address() -> str:
    return SERVER.address


def dummy(seed: int, n: int = N, **config: object) -> "DummyVecEnv":
    """SB3's reference: one SvcEnv per copy, copy i seeded with seed + i, under Monitor."""
    return DummyVecEnv([lambda i=i: Monitor(SvcEnv(address(), seed=seed + i, **config))
                        for i in range(n)])


class ConventionsTest(unittest.TestCase):
    def test_is_a_vec_env_with_the_single_env_spaces(self) -> None:
        with_closing = SvcVecEnv(address(), N, seed=1, **SMALL)
        try:
            self.assertIsInstance(with_closing, VecEnv)
            self.assertEqual(with_closing.num_envs, N)
            self.assertEqual(with_closing.observation_space.shape, (4, 11, 11))
            self.assertEqual(with_closing.observation_space.dtype, np.uint8)
            self.assertEqual(int(with_closing.action_space.n), 5)
        finally:
            with_closing.close()

    def test_every_step_equals_dummy_vec_env_of_single_envs(self) -> None:
        # Same seeds, same actions: SB3's DummyVecEnv of SvcEnvs (each reset by DummyVecEnv
        # when it ends) and one SvcVecEnv (reset by the server in the same step) must give
        # the same observations, rewards, dones and infos, terminal_observation and
        # TimeLimit.truncated included, and the same reset_infos.
        actions = np.random.default_rng(3).integers(0, 5, size=(40, N))
        actions[actions == 4] = np.random.default_rng(4).integers(0, 4, (actions == 4).sum())
        actions[7, 1] = actions[20, 2] = 4  # two STOPs: terminated, not truncated
        ours, ref = SvcVecEnv(address(), N, seed=50, **SMALL), dummy(50, **SMALL)
        try:
            np.testing.assert_array_equal(ours.reset(), ref.reset())
            self.assertEqual(ours.reset_infos, ref.reset_infos)
            ends = {"terminated": 0, "truncated": 0}
            for t, a in enumerate(actions):
                obs, rewards, dones, infos = ours.step(a)
                r_obs, r_rewards, r_dones, r_infos = ref.step(a)
                np.testing.assert_array_equal(obs, r_obs, f"step {t}")
                np.testing.assert_array_equal(rewards, r_rewards, f"step {t}")
                self.assertEqual(rewards.dtype, r_rewards.dtype)
                np.testing.assert_array_equal(dones, r_dones, f"step {t}")
                self.assertEqual(dones.dtype, np.bool_)
                for i in range(N):
                    mine, theirs = dict(infos[i]), dict(r_infos[i])
                    if dones[i]:
                        np.testing.assert_array_equal(mine.pop("terminal_observation"),
                                                      theirs.pop("terminal_observation"))
                        episode, r_episode = mine.pop("episode"), theirs.pop("episode")
                        self.assertEqual(episode["l"], r_episode["l"])
                        self.assertAlmostEqual(episode["r"], r_episode["r"], places=4)
                        ends["truncated" if mine["TimeLimit.truncated"] else "terminated"] += 1
                    self.assertEqual(mine, theirs, f"step {t}, copy {i}")
                    self.assertTrue(SPEC_INFO_KEYS <= set(mine))
                self.assertEqual(ours.reset_infos, ref.reset_infos, f"step {t}")
            self.assertGreater(ends["terminated"], 0, "the STOPs ended episodes")
            self.assertGreater(ends["truncated"], 0, "max_steps truncated episodes")
        finally:
            ours.close()
            ref.close()

    def test_observations_are_writable_and_torch_takes_them_silently(self) -> None:
        with SvcEnv(address(), seed=2, **SMALL) as env:
            obs, _ = env.reset()
            self.assertTrue(obs.flags.writeable)
            obs2, *_ = env.step(0)
            self.assertTrue(obs2.flags.writeable)
        venv = SvcVecEnv(address(), N, seed=2, **SMALL)
        try:
            first = venv.reset()
            kept = first.copy()
            obs, _, _, infos = venv.step(np.zeros(N, dtype=np.int64))
            self.assertTrue(first.flags.writeable and obs.flags.writeable)
            np.testing.assert_array_equal(first, kept, "a step never overwrites an earlier obs")
            first[:] = 0  # ours to write
            with warnings.catch_warnings():
                warnings.simplefilter("error")  # PyTorch's "not writable" UserWarning fails
                tensor = obs_as_tensor(obs, torch.device("cpu"))
            self.assertEqual(tuple(tensor.shape), (N, 4, 11, 11))
        finally:
            venv.close()

    def test_a2c_learns_through_it_without_warnings(self) -> None:
        venv = SvcVecEnv(address(), N, seed=3, **SMALL)
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                model = A2C("MlpPolicy", venv, n_steps=5, seed=0, device="cpu")
                model.learn(200)
            self.assertEqual([str(w.message) for w in caught], [])
            self.assertGreater(len(model.ep_info_buffer), 0, "the 'episode' infos reach SB3")
            self.assertEqual(model.num_timesteps, 200)
        finally:
            venv.close()

    def test_sb3_wrappers_and_evaluate_policy_run_through_it(self) -> None:
        venv = SvcVecEnv(address(), N, seed=4, **SMALL)
        try:
            wrapped = VecNormalize(VecFrameStack(VecMonitor(VecCheckNan(venv,
                                                                        raise_exception=True)),
                                                 n_stack=2), norm_reward=False)
            obs = wrapped.reset()
            self.assertEqual(obs.shape, (N, 8, 11, 11))
            episodes = 0
            for _ in range(30):
                obs, rewards, dones, infos = wrapped.step(np.ones(N, dtype=np.int64))
                episodes += sum("episode" in info for info, done in zip(infos, dones) if done)
            self.assertGreater(episodes, 0)
            model = A2C("MlpPolicy", venv, n_steps=5, seed=0, device="cpu")
            mean, _ = evaluate_policy(model, venv, n_eval_episodes=4, warn=False)
            self.assertTrue(np.isfinite(mean))
        finally:
            venv.close()

    def test_seed_then_reset_gives_the_single_envs_maps(self) -> None:
        venv = SvcVecEnv(address(), 3, seed=5, render_mode="rgb_array", cell_px=1, **SMALL)
        try:
            self.assertEqual(venv.seed(700), [700, 701, 702])
            obs = venv.reset()
            pictures = venv.get_images()
            for i in range(3):
                with SvcEnv(address(), seed=700 + i, render_mode="rgb_array", cell_px=1,
                            **SMALL) as single:
                    one, _ = single.reset()
                    np.testing.assert_array_equal(obs[i], one, f"copy {i}")
                    np.testing.assert_array_equal(pictures[i], single.render(), f"copy {i}")
            tiled = venv.render(mode="rgb_array")
            self.assertEqual(tiled.ndim, 3)
            # The seeds are used once: the next reset draws new maps.
            self.assertFalse(np.array_equal(venv.reset(), obs))
        finally:
            venv.close()

    def test_attributes_and_methods(self) -> None:
        venv = SvcVecEnv(address(), 3, seed=6, render_mode="rgb_array", cell_px=1, **SMALL)
        try:
            self.assertEqual(venv.get_attr("render_mode"), ["rgb_array"] * 3)
            self.assertEqual(venv.get_attr("observation_space", indices=[1]),
                             [venv.observation_space])
            self.assertEqual(venv.env_method("get_wrapper_attr", "max_steps"), [12] * 3)
            with self.assertRaisesRegex(AttributeError, "live on the server"):
                venv.get_attr("np_random")
            with self.assertRaisesRegex(AttributeError, "fixed when they are made"):
                venv.set_attr("render_mode", None)
            with self.assertRaisesRegex(AttributeError, "render, reset"):
                venv.env_method("close")
            with self.assertRaisesRegex(ValueError, "no reset options"):
                venv.set_options({"reset_mask": [True] * 3})
            self.assertEqual(venv.env_is_wrapped(Monitor), [False] * 3)
            venv.reset()
            frames = venv.env_method("render", indices=[0, 2])
            self.assertEqual([f.shape for f in frames], [frames[0].shape] * 2)
            # reset one copy with a seed: that copy shows seed 900's map, the others go on.
            before = venv.step(np.zeros(3, dtype=np.int64))[0].copy()
            (obs1, info1), = venv.env_method("reset", seed=900, indices=[1])
            with SvcEnv(address(), seed=900, **SMALL) as single:
                one, _ = single.reset()
            np.testing.assert_array_equal(obs1, one)
            self.assertEqual(info1["steps"], 0)
            self.assertEqual(venv.reset_infos[1], info1)
            obs, *_ = venv.step(np.zeros(3, dtype=np.int64))
            self.assertEqual(obs.shape, before.shape)
        finally:
            venv.close()

    def test_step_errors_and_close(self) -> None:
        venv = SvcVecEnv(address(), 2, seed=7, **SMALL)
        with self.assertRaisesRegex(Exception, "reset"):
            venv.step_async(np.zeros(2, dtype=np.int64))
        venv.reset()
        with self.assertRaisesRegex(RuntimeError, "without a step_async"):
            venv.step_wait()
        venv.step_async(np.zeros(2, dtype=np.int64))
        with self.assertRaisesRegex(RuntimeError, "before step_wait"):
            venv.step_async(np.zeros(2, dtype=np.int64))
        obs = venv.reset()  # cancels the step in flight, as SB3's VecEnv.reset says
        self.assertEqual(obs.shape, (2, 4, 11, 11))
        venv.step_async(np.zeros(2, dtype=np.int64))
        venv.close()  # with a step in flight
        venv.close()
        with self.assertRaises(ValueError):
            SvcVecEnv(address(), 0)
        with self.assertRaisesRegex(TypeError, "unknown configuration field"):
            SvcVecEnv(address(), 2, hieght=3)

    def test_importing_svc_client_needs_neither_sb3_nor_torch(self) -> None:
        # A fresh process, also because PyTorch warns about a non-writable array only once
        # per process: here no earlier test can have taken that warning first.
        code = "\n".join([
            "import sys, warnings, svc_client",
            "assert 'stable_baselines3' not in sys.modules, 'sb3 imported'",
            "assert 'torch' not in sys.modules, 'torch imported'",
            "import torch, numpy as np",
            "from svc_client.sb3 import SvcVecEnv",
            "warnings.simplefilter('error')",
            f"venv = SvcVecEnv({address()!r}, 2, seed=9, height=10, width=10, max_steps=2)",
            "torch.as_tensor(venv.reset())",
            "for _ in range(3):",
            "    obs, _, dones, infos = venv.step(np.array([4, 0]))",
            "    torch.as_tensor(obs)",
            "    [torch.as_tensor(i['terminal_observation']) for i in infos if 'terminal_observation' in i]",
            "venv.close()",
        ])
        done = subprocess.run([sys.executable, "-c", code], env=dict(os.environ),
                              capture_output=True, text=True, timeout=120)
        self.assertEqual(done.returncode, 0, done.stderr)

if __name__ == "__main__":
    unittest.main()
