"""SvcVectorEnv against a real svc-server: Gymnasium 1.x vector shapes and autoreset modes."""

from __future__ import annotations

import unittest

import numpy as np

from svc_client import FailedPreconditionError, InvalidArgumentError, SvcEnv, SvcVectorEnv

from svc_testing import SPEC_INFO_KEYS, ModuleServer

SERVER = ModuleServer()
setUpModule, tearDownModule = SERVER.start, SERVER.stop
# Bump walls and no STOP in the actions below: episodes end only where a test says.
SHORT = dict(height=12, width=12, max_steps=3, collision="bump")
UP, STOP = 0, 4


def address() -> str:
    return SERVER.address


class ShapesTest(unittest.TestCase):
    def test_reset_and_step_shapes_dtypes_and_spaces(self) -> None:
        with SvcVectorEnv(address(), 4, seed=10, height=12, width=12) as envs:
            self.assertEqual(envs.num_envs, 4)
            self.assertEqual(envs.single_observation_space.shape, (4, 11, 11))
            self.assertEqual(envs.observation_space.shape, (4, 4, 11, 11))
            self.assertEqual(int(envs.single_action_space.n), 5)
            self.assertEqual(envs.action_space.sample().shape, (4,))
            obs, infos = envs.reset()
            self.assertEqual((obs.shape, obs.dtype), ((4, 4, 11, 11), np.uint8))
            self.assertTrue(envs.observation_space.contains(obs))
            self.assertTrue(SPEC_INFO_KEYS <= set(infos))
            for key in SPEC_INFO_KEYS:
                self.assertEqual(infos[key].shape, (4,), key)
                self.assertTrue(infos["_" + key].all(), key)  # Gymnasium's per-key mask
            obs, rewards, terminated, truncated, infos = envs.step(
                np.array([2, 3, 1, 0]))
            self.assertEqual(obs.shape, (4, 4, 11, 11))
            self.assertEqual((rewards.shape, rewards.dtype), ((4,), np.float32))
            self.assertEqual((terminated.shape, terminated.dtype), ((4,), np.bool_))
            self.assertEqual((truncated.shape, truncated.dtype), ((4,), np.bool_))
            np.testing.assert_array_equal(infos["steps"], [1, 1, 1, 1])
            np.testing.assert_allclose(infos["return"], rewards, rtol=1e-6)

    def test_copy_i_is_seeded_with_seed_plus_i(self) -> None:
        with SvcVectorEnv(address(), 3, height=12, width=12) as envs, \
                SvcEnv(address(), height=12, width=12) as single:
            obs, infos = envs.reset(seed=100)
            for i in range(3):
                one, info = single.reset(seed=100 + i)
                self.assertEqual(obs[i].tobytes(), one.tobytes(), f"copy {i}")
                self.assertEqual(infos["initial_dirt"][i], info["initial_dirt"])

    def test_same_seed_same_bytes(self) -> None:
        actions = np.random.default_rng(1).integers(0, 4, size=(20, 3))
        traces = []
        for _ in range(2):
            with SvcVectorEnv(address(), 3, seed=5, height=12, width=12,
                              collision="bump") as envs:
                obs, _ = envs.reset(seed=5)
                trace = [obs.tobytes()]
                for a in actions:
                    obs, rewards, *_ = envs.step(a)
                    trace += [obs.tobytes(), rewards.tobytes()]
                traces.append(trace)
        self.assertEqual(traces[0], traces[1])

    def test_wrong_number_of_actions_is_invalid_argument(self) -> None:
        with SvcVectorEnv(address(), 2, seed=1, height=12, width=12) as envs:
            envs.reset()
            with self.assertRaises(InvalidArgumentError) as caught:
                envs.step([0, 0, 0])
            self.assertEqual(caught.exception.field, "actions")

    def test_render_gives_one_frame_per_copy(self) -> None:
        with SvcVectorEnv(address(), 2, seed=1, render_mode="rgb_array", cell_px=2,
                          height=12, width=12) as envs:
            envs.reset()
            frames = envs.render()
            assert frames is not None
            self.assertEqual([f.shape for f in frames], [(24, 48, 3)] * 2)

    def test_close_twice(self) -> None:
        envs = SvcVectorEnv(address(), 2, seed=1, height=12, width=12)
        envs.close()
        envs.close()


class AutoresetTest(unittest.TestCase):
    def test_next_step_returns_last_obs_then_new_episode_with_reward_zero(self) -> None:
        with SvcVectorEnv(address(), 2, seed=20, autoreset_mode="next_step", **SHORT) as envs:
            envs.reset()
            # Copy 0 stops (terminated) at step 1; copy 1 goes on.
            obs, rewards, terminated, truncated, infos = envs.step([STOP, UP])
            np.testing.assert_array_equal(terminated, [True, False])
            np.testing.assert_array_equal(infos["steps"], [1, 1])
            self.assertNotIn("final_obs", infos)
            # The next step ignores copy 0's action and starts its new episode.
            obs, rewards, terminated, truncated, infos = envs.step([STOP, UP])
            self.assertEqual(rewards[0], 0.0)
            self.assertFalse(terminated[0] or truncated[0])
            np.testing.assert_array_equal(infos["steps"], [0, 2])
            self.assertEqual(infos["return"][0], 0.0)
            # Copy 1 is truncated at max_steps = 3, then restarts the same way.
            _, _, terminated, truncated, infos = envs.step([UP, UP])
            np.testing.assert_array_equal(truncated, [False, True])
            np.testing.assert_array_equal(infos["steps"], [1, 3])
            _, rewards, terminated, truncated, infos = envs.step([UP, UP])
            self.assertEqual(rewards[1], 0.0)
            np.testing.assert_array_equal(infos["steps"], [2, 0])

    def test_same_step_puts_the_final_obs_and_info_beside_the_new_episode(self) -> None:
        with SvcVectorEnv(address(), 2, seed=30, autoreset_mode="same_step", **SHORT) as envs, \
                SvcVectorEnv(address(), 2, seed=30, autoreset_mode="next_step", **SHORT) as ref:
            envs.reset(seed=30)
            ref.reset(seed=30)
            obs, _, terminated, _, infos = envs.step([STOP, UP])
            ref_obs, *_ = ref.step([STOP, UP])  # next_step returns the last obs itself
            np.testing.assert_array_equal(terminated, [True, False])
            np.testing.assert_array_equal(infos["_final_obs"], [True, False])
            np.testing.assert_array_equal(infos["_final_info"], [True, False])
            self.assertIsNone(infos["final_obs"][1])
            final = infos["final_obs"][0]
            self.assertEqual(final.shape, envs.single_observation_space.shape)
            self.assertEqual(final.tobytes(), ref_obs[0].tobytes())
            self.assertEqual(infos["final_info"]["steps"][0], 1)
            self.assertTrue(infos["final_info"]["_steps"][0])
            self.assertFalse(infos["final_info"]["_steps"][1])
            # The observation and info returned are the new episode's.
            np.testing.assert_array_equal(infos["steps"], [0, 1])
            self.assertNotEqual(obs[0].tobytes(), final.tobytes())
            _, _, _, _, infos = envs.step([UP, UP])
            self.assertNotIn("final_obs", infos, "nothing ended in this step")

    def test_disabled_refuses_to_step_an_ended_copy_until_it_is_reset(self) -> None:
        with SvcVectorEnv(address(), 2, seed=40, autoreset_mode="disabled", **SHORT) as envs:
            envs.reset()
            _, _, terminated, _, _ = envs.step([STOP, UP])
            np.testing.assert_array_equal(terminated, [True, False])
            with self.assertRaises(FailedPreconditionError) as caught:
                envs.step([UP, UP])
            self.assertEqual(caught.exception.code, "FAILED_PRECONDITION")
            self.assertIn("actions", caught.exception.field)
            obs, infos = envs.reset(options={"reset_mask": [True, False]})
            self.assertEqual(obs.shape[0], 2, "the result holds every copy")
            np.testing.assert_array_equal(infos["steps"], [0, 1])
            _, _, _, _, infos = envs.step([UP, UP])
            np.testing.assert_array_equal(infos["steps"], [1, 2])

    def test_unknown_autoreset_mode_is_refused(self) -> None:
        with self.assertRaises(ValueError):
            SvcVectorEnv(address(), 2, autoreset_mode="sometimes")


if __name__ == "__main__":
    unittest.main()
