"""SvcEnv against a real svc-server: the Gymnasium single-environment contract."""

from __future__ import annotations

import os
import tempfile
import unittest
from typing import Any, List

import numpy as np

import svc_client
from svc_client._proto import pb
from svc_client import (Connection, FailedPreconditionError, InvalidArgumentError,
                        ProtocolVersionError, ResetNeeded, SvcEnv, SvcError, SvcVectorEnv)

from svc_testing import SPEC_INFO_KEYS, ModuleServer

SERVER = ModuleServer()
setUpModule, tearDownModule = SERVER.start, SERVER.stop
SMALL = dict(height=12, width=12)
ROBOT_GRAY = 76  # docs/world.md: red (255, 0, 0) in BT.601 grey
ROBOT_CELL = 5   # svc.proto: CELL_ROBOT


def address() -> str:
    return SERVER.address


def rollout(env: SvcEnv, actions: List[int], seed: int) -> List[Any]:
    """Observation bytes, rewards and infos of a fixed action sequence (stops at the end)."""
    obs, info = env.reset(seed=seed)
    trace: List[Any] = [obs.tobytes(), info]
    for action in actions:
        obs, reward, terminated, truncated, info = env.step(action)
        trace += [obs.tobytes(), reward, terminated, truncated, info]
        if terminated or truncated:
            break
    return trace


class SpacesAndShapesTest(unittest.TestCase):
    def test_default_observation_is_four_stacked_11x11_grey_frames(self) -> None:
        with SvcEnv(address(), seed=3, **SMALL) as env:
            self.assertEqual(env.observation_space.shape, (4, 11, 11))
            self.assertEqual(env.observation_space.dtype, np.uint8)
            self.assertTrue(np.all(env.observation_space.low == 0))
            self.assertTrue(np.all(env.observation_space.high == 255))
            self.assertEqual(int(env.action_space.n), 5)
            self.assertEqual(env.action_names, ("UP", "LEFT", "RIGHT", "DOWN", "STOP"))
            self.assertEqual(env.action_names, tuple(a.name for a in svc_client.ACTIONS))
            obs, info = env.reset()
            self.assertIsInstance(obs, np.ndarray)
            self.assertEqual((obs.shape, obs.dtype), ((4, 11, 11), np.uint8))
            self.assertTrue(env.observation_space.contains(obs))
            self.assertEqual(obs[-1, 5, 5], ROBOT_GRAY, "the robot is drawn at the centre")
            # At reset every frame is the first view (docs/world.md, The sensor window).
            for frame in obs[:-1]:
                np.testing.assert_array_equal(frame, obs[-1])
            for _ in range(3):
                action = env.action_space.sample()
                self.assertTrue(env.action_space.contains(action))
                obs, reward, terminated, truncated, info = env.step(action)
                self.assertEqual((obs.shape, obs.dtype), ((4, 11, 11), np.uint8))
                self.assertIsInstance(reward, float)
                self.assertIsInstance(terminated, bool)
                self.assertIsInstance(truncated, bool)
                self.assertIsInstance(info, dict)
                if terminated or truncated:
                    break

    def test_cells_and_rgb_observation_spaces_follow_the_server_spec(self) -> None:
        with SvcEnv(address(), seed=4, observation="cells", frames=2, view_radius=3,
                    **SMALL) as env:
            self.assertEqual(env.observation_space.shape, (2, 7, 7))
            self.assertTrue(np.all(env.observation_space.high == ROBOT_CELL))
            obs, _ = env.reset()
            self.assertEqual(obs.shape, (2, 7, 7))
            self.assertLessEqual(int(obs.max()), ROBOT_CELL)
            self.assertEqual(obs[-1, 3, 3], ROBOT_CELL)
        with SvcEnv(address(), seed=4, observation="rgb", **SMALL) as env:
            self.assertEqual(env.observation_space.shape, (11, 11, 3))
            obs, _ = env.reset()
            self.assertEqual(tuple(obs[5, 5]), (255, 0, 0))

    def test_info_keys_are_the_spec_metrics_and_add_up(self) -> None:
        with SvcEnv(address(), seed=5, collision="bump", **SMALL) as env:
            _, info = env.reset()
            self.assertEqual(set(info), SPEC_INFO_KEYS)
            self.assertEqual(info["steps"], 0)
            rng = np.random.default_rng(0)
            total = 0.0
            for step in range(1, 31):
                _, reward, terminated, truncated, info = env.step(int(rng.integers(4)))
                total += reward
                self.assertEqual(set(info), SPEC_INFO_KEYS)
                self.assertEqual(info["steps"], step)
                self.assertEqual(info["cleaned"] + info["dirt_left"], info["initial_dirt"])
                self.assertAlmostEqual(info["return"], total, places=4)
                self.assertAlmostEqual(info["efficiency"], info["cleaned"] / step)
                if info["initial_dirt"]:
                    self.assertAlmostEqual(info["dirt_cleaned"],
                                           info["cleaned"] / info["initial_dirt"])
                self.assertFalse(terminated, "bump walls and no STOP: nothing terminates")
                self.assertFalse(truncated)


class DeterminismTest(unittest.TestCase):
    ACTIONS = [2, 2, 3, 3, 1, 0, 2, 3, 3, 2, 1, 1, 0, 0, 2] * 2

    def test_same_seed_gives_same_bytes_in_two_envs(self) -> None:
        with SvcEnv(address(), **SMALL) as a, SvcEnv(address(), **SMALL) as b:
            first = rollout(a, self.ACTIONS, seed=42)
            self.assertEqual(first, rollout(b, self.ACTIONS, seed=42))
            self.assertEqual(first, rollout(a, self.ACTIONS, seed=42), "reset(seed) twice")
            other = rollout(b, self.ACTIONS, seed=43)
            self.assertNotEqual(first[:2], other[:2], "another seed, another map")

    def test_construction_seed_fixes_the_first_episode(self) -> None:
        with SvcEnv(address(), seed=9, generator="rooms", height=16, width=16) as a, \
                SvcEnv(address(), seed=9, generator="rooms", height=16, width=16) as b:
            obs_a, info_a = a.reset()
            obs_b, info_b = b.reset()
            self.assertEqual(obs_a.tobytes(), obs_b.tobytes())
            self.assertEqual(info_a, info_b)


class RenderTest(unittest.TestCase):
    def test_rgb_array_is_world_plus_sensor_view_with_a_red_robot(self) -> None:
        with SvcEnv(address(), render_mode="rgb_array", seed=6, cell_px=4, **SMALL) as env:
            env.reset()
            frame = env.render()
            assert frame is not None
            # render.h: height * cell_px high, world width * cell_px + a square view wide.
            self.assertEqual(frame.shape, (48, 96, 3))
            self.assertEqual(frame.dtype, np.uint8)
            red = np.all(frame == (255, 0, 0), axis=-1)
            self.assertTrue(red[:, :48].any(), "the robot is red in the world view")
            self.assertTrue(red[:, 48:].any(), "and in the sensor view")
            env.step(3)
            self.assertEqual(env.render().shape, (48, 96, 3))

    def test_without_render_mode_render_returns_none(self) -> None:
        with SvcEnv(address(), seed=6, **SMALL) as env:
            env.reset()
            self.assertIsNone(env.render())

    def test_unknown_render_mode_is_refused(self) -> None:
        with self.assertRaises(ValueError):
            SvcEnv(address(), render_mode="human")


class ConfigTest(unittest.TestCase):
    def test_max_steps_truncates_with_bump_collisions(self) -> None:
        with SvcEnv(address(), seed=7, max_steps=20, collision="bump", **SMALL) as env:
            self.assertEqual(env.max_steps, 20)
            self.assertEqual(env.server_spec.config.height, 12)
            env.reset()
            for step in range(1, 21):
                _, _, terminated, truncated, info = env.step(step % 4)  # never STOP
                self.assertFalse(terminated)
                self.assertEqual(truncated, step == 20, f"step {step}")
            self.assertEqual(info["steps"], 20)
            with self.assertRaises(FailedPreconditionError) as caught:
                env.step(0)
            self.assertEqual(caught.exception.code, "FAILED_PRECONDITION")
            _, info = env.reset()
            self.assertEqual(info["steps"], 0)

    def test_stop_terminates_with_penalty_per_dirt_left(self) -> None:
        with SvcEnv(address(), seed=8, **SMALL) as env:
            _, info = env.reset()
            _, reward, terminated, truncated, _ = env.step(4)
            self.assertTrue(terminated)
            self.assertFalse(truncated)
            self.assertAlmostEqual(reward, -1.0 * info["dirt_left"], places=4)

    def test_map_file_is_sent_and_played(self) -> None:
        rows = ["##########",
                "#R.dd....#",
                "#........#",
                "#..B.....#",
                "#........#",
                "#........#",
                "#........#",
                "##########"]
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "room.txt")
            with open(path, "w", encoding="ascii") as f:
                f.write("\n".join(rows) + "\n")
            with SvcEnv(address(), map_file=path, collision="bump") as env:
                self.assertEqual((env.server_spec.config.height, env.server_spec.config.width),
                                 (8, 10))
                _, info = env.reset()
                self.assertEqual(info["initial_dirt"], 2)
                rewards = [env.step(2)[1] for _ in range(3)]  # . then d then d
                self.assertEqual([round(r, 4) for r in rewards], [-0.2, 1.0, 1.0])
                _, reward, _, _, info = env.step(0)  # into the top wall: a bump
                self.assertAlmostEqual(reward, -1.0)
                self.assertEqual((info["cleaned"], info["collisions"]), (2, 1))

    def test_a_bad_map_file_is_named_in_the_servers_refusal(self) -> None:
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "ragged.txt")
            with open(path, "w", encoding="ascii") as f:
                f.write("##########\n#R.......#\n#....#\n##########\n")
            for owner in (SvcEnv, lambda *a, **k: SvcVectorEnv(*a, num_envs=2, **k)):
                with self.subTest(owner=owner):
                    with self.assertRaises(InvalidArgumentError) as caught:
                        owner(address(), timeout=5.0, map_file=path)
                    self.assertEqual(caught.exception.field, "config.map_data")
                    self.assertIn(f"map_file {path!r}", str(caught.exception))
            # map_data given as bytes names no file.
            with self.assertRaises(InvalidArgumentError) as caught:
                SvcEnv(address(), timeout=5.0, map_data=b"#####\n#R#\n")
            self.assertNotIn("map_file", str(caught.exception))

    def test_bad_values_are_invalid_argument_naming_the_field(self) -> None:
        for config, field in ((dict(height=3), "config.height"),
                              (dict(width=5000), "config.width"),
                              (dict(view_radius=0), "config.view_radius"),
                              (dict(map_data=b"not a map"), "config.map_data")):
            with self.subTest(config=config):
                with self.assertRaises(InvalidArgumentError) as caught:
                    SvcEnv(address(), timeout=5.0, **config)
                self.assertEqual(caught.exception.code, "INVALID_ARGUMENT")
                self.assertEqual(caught.exception.field, field)
                self.assertIsInstance(caught.exception, ValueError)
        with SvcEnv(address(), seed=1, **SMALL) as env:  # the server still serves
            self.assertEqual(env.reset()[0].shape, (4, 11, 11))

    def test_unknown_field_is_a_type_error_naming_it(self) -> None:
        with self.assertRaises(TypeError) as caught:
            SvcEnv(address(), heigth=12)
        self.assertIn("heigth", str(caught.exception))
        self.assertIn("height", str(caught.exception))
        with self.assertRaises(InvalidArgumentError) as bad_name:
            SvcEnv(address(), generator="maze")
        self.assertEqual(bad_name.exception.field, "config.generator")


class LifecycleTest(unittest.TestCase):
    def test_step_before_reset_is_refused(self) -> None:
        with SvcEnv(address(), seed=1, **SMALL) as env:
            with self.assertRaises(ResetNeeded):
                env.step(0)

    def test_bad_actions_are_invalid_argument(self) -> None:
        with SvcEnv(address(), seed=1, **SMALL) as env:
            env.reset()
            for action in (5, 7, -1, 300):
                with self.subTest(action=action):
                    with self.assertRaises(InvalidArgumentError) as caught:
                        env.step(action)
                    self.assertTrue(caught.exception.field.startswith("actions"),
                                    caught.exception.field)
            self.assertEqual(env.step(2)[4]["steps"], 1, "a refused action is not a step")

    def test_close_twice_and_context_manager(self) -> None:
        env = SvcEnv(address(), seed=1, **SMALL)
        env.reset()
        env.close()
        env.close()
        with self.assertRaises(SvcError):
            env.step(0)
        with SvcEnv(address(), seed=1, **SMALL) as env2:
            env2.reset()
        env2.close()

    def test_close_frees_the_handle_on_the_server(self) -> None:
        env = SvcEnv(address(), seed=1, **SMALL)
        handle, identity = env.handle, env.connection.routing_id
        env.close()
        with Connection(address(), connect=False) as conn:
            conn.routing_id = identity  # before its socket opens: speak as that client
            with self.assertRaises(SvcError) as caught:
                conn.call(pb.Request(reset=pb.ResetRequest(handle=handle)), "reset")
        self.assertEqual(caught.exception.code, "NOT_FOUND")


class HandshakeTest(unittest.TestCase):
    def test_server_refuses_another_protocol_version_then_serves(self) -> None:
        with Connection(address(), connect=False) as conn:
            with self.assertRaises(ProtocolVersionError) as caught:
                conn.hello(protocol_version=2)
            self.assertEqual(caught.exception.code, "FAILED_PRECONDITION")
            reply = conn.hello()
            self.assertEqual(reply.protocol_version, 1)
            self.assertGreater(reply.limits.max_grid_side, 0)


if __name__ == "__main__":
    unittest.main()
