"""With Gymnasium installed: the registered id, make_vec, and Gymnasium's own check_env.

Gymnasium is not a Debian package; CTest puts the vendored copy of Gymnasium 1.3.0 on
PYTHONPATH when ``../shared/vendor/gymnasium-1.3.0`` exists beside the checkout, and this
module is skipped with that message when it does not.
"""

from __future__ import annotations

import unittest
import warnings
import numpy as np

try:
    import gymnasium
    from gymnasium.utils.env_checker import check_env
except ImportError:  # pragma: no cover - depends on the machine
    gymnasium = None

import svc_client
from svc_client import ENV_ID, SvcEnv, SvcVectorEnv

from svc_testing import SPEC_INFO_KEYS, ModuleServer

SERVER = ModuleServer()
tearDownModule = SERVER.stop
SMALL = dict(height=12, width=12, max_steps=40, collision="bump")


def setUpModule() -> None:
    if gymnasium is None:
        raise unittest.SkipTest("gymnasium is not installed (not a Debian package): put "
                                "../shared/vendor/gymnasium-1.3.0 on PYTHONPATH")
    SERVER.start()


def address() -> str:
    return SERVER.address


class GymnasiumTest(unittest.TestCase):
    def test_svc_env_is_a_gymnasium_env_with_gymnasium_spaces(self) -> None:
        self.assertTrue(svc_client.HAVE_GYMNASIUM)
        with SvcEnv(address(), seed=1, **SMALL) as env:
            self.assertIsInstance(env, gymnasium.Env)
            self.assertIsInstance(env.observation_space, gymnasium.spaces.Box)
            self.assertIsInstance(env.action_space, gymnasium.spaces.Discrete)

    def test_check_env_passes_without_warnings(self) -> None:
        # Made by id, so that the env has a spec and check_env also re-makes it in the other
        # render modes.
        env = gymnasium.make(ENV_ID, address=address(), seed=2, render_mode="rgb_array",
                             **SMALL)
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                check_env(env.unwrapped)
            self.assertEqual([str(w.message) for w in caught], [])
        finally:
            env.close()

    def test_check_env_passes_for_every_observation_mode(self) -> None:
        for mode in ("cells", "rgb", "memory"):
            with self.subTest(observation=mode), \
                    SvcEnv(address(), seed=3, observation=mode, **SMALL) as env:
                check_env(env, skip_render_check=True)

    def test_make_by_id_passes_address_and_config(self) -> None:
        self.assertIn(ENV_ID, gymnasium.registry)
        env = gymnasium.make(ENV_ID, address=address(), seed=4, render_mode="rgb_array",
                             observation="cells", **SMALL)
        try:
            self.assertIsInstance(env.unwrapped, SvcEnv)
            self.assertEqual(env.observation_space.shape, (4, 11, 11))  # 4 frames of kinds
            self.assertEqual(int(env.observation_space.high.max()), 5)  # CELL_ROBOT
            obs, info = env.reset(seed=4)
            self.assertIn(obs, env.observation_space)
            steps, terminated, truncated = 0, False, False
            while not (terminated or truncated):  # the four moves: only max_steps ends it
                obs, reward, terminated, truncated, info = env.step(steps % 4)
                steps += 1
            self.assertTrue(truncated)
            self.assertEqual(steps, 40)
            self.assertEqual(set(info), set(SPEC_INFO_KEYS))
            self.assertEqual(env.render().shape[2], 3)
        finally:
            env.close()

    def test_make_vec_uses_one_server_handle_for_all_copies(self) -> None:
        envs = gymnasium.make_vec(ENV_ID, num_envs=6, address=address(), seed=10, **SMALL)
        try:
            self.assertIsInstance(envs.unwrapped, SvcVectorEnv)
            self.assertIsInstance(envs, gymnasium.vector.VectorEnv)
            self.assertEqual(envs.num_envs, 6)
            self.assertEqual(envs.metadata["autoreset_mode"],
                             gymnasium.vector.AutoresetMode.NEXT_STEP)
            obs, infos = envs.reset()
            self.assertEqual(obs.shape, (6, 4, 11, 11))
            obs, rewards, terminated, truncated, infos = envs.step(np.zeros(6, dtype=np.int64))
            self.assertEqual(rewards.shape, (6,))
            self.assertTrue(np.all(infos["steps"] == 1))
            self.assertTrue(np.all(infos["_steps"]))
        finally:
            envs.close()

    def test_unknown_configuration_through_make_is_a_type_error(self) -> None:
        with self.assertRaisesRegex(TypeError, "heigth"):
            gymnasium.make(ENV_ID, address=address(), heigth=12)


if __name__ == "__main__":
    unittest.main()
