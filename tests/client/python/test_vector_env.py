"""SvcVectorEnv against a real svc-server: Gymnasium 1.x vector shapes and autoreset modes."""

from __future__ import annotations

import unittest

import numpy as np

from svc_client import (Connection, FailedPreconditionError, InvalidArgumentError, SvcEnv,
                        SvcVectorEnv, UnimplementedError)
from svc_client._proto import pb
from svc_client.handle import RemoteHandle

from svc_testing import SPEC_INFO_KEYS, FakePeer, ModuleServer, hello_reply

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

    def test_actions_and_copies_of_the_wrong_kind_are_invalid_arguments(self) -> None:
        with SvcVectorEnv(address(), 2, seed=1, height=12, width=12) as envs:
            envs.reset()
            for bad in (["UP", "UP"], [None, 0]):
                with self.assertRaises(InvalidArgumentError) as caught:
                    envs.step(bad)
                self.assertEqual(caught.exception.field, "actions")
            envs.step([0, 0])  # and the env goes on
        # The handle layer under both envs: copy indices are checked before protobuf sees them.
        with Connection(address()) as connection:
            config = pb.EnvConfig(height=12, width=12)
            handle = RemoteHandle(connection, config, 2, 1, pb.AUTORESET_MODE_NEXT_STEP)
            for copies in ([-1], [2], ["0"]):
                with self.assertRaises(InvalidArgumentError) as caught:
                    handle.reset(copies=copies)
                self.assertEqual(caught.exception.field, "copies")
            with self.assertRaises(InvalidArgumentError) as caught:
                handle.render(-1)
            self.assertEqual(caught.exception.field, "copy")
            self.assertEqual(handle.reset(copies=[1]).observations.shape[0], 2)

    def test_render_gives_one_frame_per_copy(self) -> None:
        with SvcVectorEnv(address(), 2, seed=1, render_mode="rgb_array", cell_px=2,
                          height=12, width=12) as envs:
            envs.reset()
            frames = envs.render()
            assert frames is not None
            self.assertEqual([f.shape for f in frames], [(24, 48, 3)] * 2)

    def test_arrays_are_writable_and_never_overwritten_by_a_later_step(self) -> None:
        with SvcVectorEnv(address(), 2, seed=8, autoreset_mode="same_step", **SHORT) as envs:
            obs, infos = envs.reset()
            kept = obs.copy()
            new_obs, rewards, terminated, truncated, infos = envs.step([STOP, UP])
            for name, array in (("obs", obs), ("step obs", new_obs), ("rewards", rewards),
                                ("terminated", terminated), ("cleaned", infos["cleaned"]),
                                ("final_obs", infos["final_obs"][0])):
                self.assertTrue(array.flags.writeable, name)
            np.testing.assert_array_equal(obs, kept, "the reset's arrays are the reset's")
            obs[:] = 0  # ours: writing it changes nothing the client holds
            again, *_ = envs.step([UP, UP])
            self.assertTrue(again.any())

    def test_close_twice(self) -> None:
        envs = SvcVectorEnv(address(), 2, seed=1, height=12, width=12)
        envs.close()
        envs.close()


class PerCopySeedsTest(unittest.TestCase):
    """reset(seed=[s0, s1, ...]), Gymnasium's per-copy seeds (ResetRequest.seeds)."""

    @staticmethod
    def alone(seed: int, **config: object) -> tuple:
        """The first view and the whole map (render) of a fresh single env with ``seed``."""
        with SvcEnv(address(), seed=seed + 1, render_mode="rgb_array", cell_px=1,
                    **config) as env:
            obs, info = env.reset(seed=seed)
            return obs, env.render(), info

    def test_each_copy_shows_the_map_of_its_own_seed(self) -> None:
        seeds = [31, 4, 2**40 + 3, 31]
        with SvcVectorEnv(address(), 4, seed=1, render_mode="rgb_array", cell_px=1,
                          height=12, width=12) as envs:
            obs, infos = envs.reset(seed=seeds)
            pictures = envs.render()
            assert pictures is not None
            for i, s in enumerate(seeds):
                view, picture, info = self.alone(s, height=12, width=12)
                np.testing.assert_array_equal(obs[i], view, f"copy {i}")
                np.testing.assert_array_equal(pictures[i], picture, f"copy {i}")
                self.assertEqual(infos["initial_dirt"][i], info["initial_dirt"])
            # numpy integers too, and an int still means seed + i.
            obs2, _ = envs.reset(seed=np.array(seeds, dtype=np.uint64))
            np.testing.assert_array_equal(obs2, obs)
            obs3, _ = envs.reset(seed=4)
            np.testing.assert_array_equal(obs3[0], obs[1])

    def test_with_a_mask_only_the_masked_copies_take_their_seeds(self) -> None:
        with SvcVectorEnv(address(), 3, seed=2, autoreset_mode="disabled", render_mode="rgb_array",
                          cell_px=1, height=12, width=12) as envs:
            envs.reset()
            kept = envs.render()
            assert kept is not None
            obs, infos = envs.reset(seed=[None, 600, 7], options={"reset_mask": np.array(
                [False, True, False])})
            np.testing.assert_array_equal(obs[1], self.alone(600, height=12, width=12)[0])
            pictures = envs.render()
            assert pictures is not None
            np.testing.assert_array_equal(pictures[0], kept[0], "copy 0 was not reset")
            np.testing.assert_array_equal(pictures[2], kept[2], "copy 2 was not reset")
            # None in the list: that copy is reset, not re-seeded (its own random stream).
            obs, _ = envs.reset(seed=[700, None, 701])
            np.testing.assert_array_equal(obs[0], self.alone(700, height=12, width=12)[0])
            np.testing.assert_array_equal(obs[2], self.alone(701, height=12, width=12)[0])

    def test_wrong_counts_are_invalid_argument_naming_the_field(self) -> None:
        with SvcVectorEnv(address(), 3, seed=3, height=12, width=12) as envs:
            obs, _ = envs.reset()
            with self.assertRaises(InvalidArgumentError) as caught:
                envs.reset(seed=[1, 2])
            self.assertEqual(caught.exception.field, "seed")
            # The server's own check, sent past the client's: INVALID_ARGUMENT "seeds".
            handle = envs.handle
            request = pb.Request(reset=pb.ResetRequest(handle=handle, seeds=[1, 2]))
            with self.assertRaises(InvalidArgumentError) as caught:
                envs.connection.call(request, "reset")
            self.assertEqual((caught.exception.code, caught.exception.field),
                             ("INVALID_ARGUMENT", "seeds"))
            request = pb.Request(reset=pb.ResetRequest(handle=handle, seed=5, seeds=[1, 2, 3]))
            with self.assertRaises(InvalidArgumentError) as caught:
                envs.connection.call(request, "reset")
            self.assertEqual(caught.exception.field, "seeds")
            with self.assertRaises(InvalidArgumentError):
                envs.reset(seed=[1, -2, 3])
            obs2, *_ = envs.step([0, 0, 0])  # nothing was reset: the copies go on
            self.assertEqual(obs2.shape, obs.shape)

    def test_a_server_that_ignores_the_seeds_is_unimplemented_not_silent(self) -> None:
        # A server older than ResetRequest.seeds parses the request, ignores the field and
        # answers a plain reset: the client must not take those maps for the seeds' ones.
        spec = pb.EnvSpec(observation_shape=[1, 1, 1], observation_dtype=pb.DTYPE_UINT8,
                          num_actions=5, num_copies=2)

        def old_server(request: pb.Request) -> list:
            which = request.WhichOneof("payload")
            if which == "hello":
                return [hello_reply(request)]
            if which == "make":
                return [pb.Response(request_id=request.request_id,
                                    make=pb.MakeResponse(handle=1, spec=spec))]
            if which == "reset":
                batch = pb.Batch(num_copies=2, observations=bytes(2))
                return [pb.Response(request_id=request.request_id,
                                    reset=pb.ResetResponse(batch=batch))]
            return [pb.Response(request_id=request.request_id, close=pb.CloseResponse())]

        with FakePeer(old_server) as peer, SvcVectorEnv(peer.address, 2, seed=1) as envs:
            envs.reset(seed=5)  # seed + i: every server knows it
            with self.assertRaises(UnimplementedError) as caught:
                envs.reset(seed=[5, 9])
            self.assertEqual(caught.exception.field, "seeds")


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
