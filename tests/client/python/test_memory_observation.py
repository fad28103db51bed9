"""The memory observation (observation="memory") through the Python client and a real server.

What SvcEnv and SvcVectorEnv receive is compared byte for byte with what the simulator library
computes in process for the same seed and actions (svc-sim-trace, built beside the tests),
same-step final observations included; level 0 is checked against a cells-mode env's window;
a bad memory_levels is an InvalidArgumentError naming the field.
"""

from __future__ import annotations

import os
import subprocess
import unittest
from typing import Any, Dict, List, Tuple

import numpy as np

from svc_client import InvalidArgumentError, SvcEnv, SvcVectorEnv, memory_planes
from svc_client._proto import pb

from svc_testing import ModuleServer

SERVER = ModuleServer()
setUpModule, tearDownModule = SERVER.start, SERVER.stop
CONFIG = dict(height=20, width=17, generator="rooms", view_radius=4, max_steps=60,
              observation="memory", memory_levels=3)
SHAPE = (6 * 3 + 2, 9, 9)
STOP = 4


def address() -> str:
    return SERVER.address


def library_trace(copies: int, seed: int, autoreset: str, config: Dict[str, Any],
                  actions: np.ndarray, shape: Tuple[int, ...] = SHAPE
                  ) -> Tuple[np.ndarray, List[Tuple[np.ndarray, Dict[int, np.ndarray]]]]:
    """The library's reset observations, then per step (observations, {copy: final obs})."""
    binary = os.environ.get("SVC_SIM_TRACE")
    if not binary:
        raise unittest.SkipTest("SVC_SIM_TRACE is not set (CTest sets it to svc-sim-trace)")
    args = [binary, str(copies), str(seed), autoreset] + [f"{k}={v}" for k, v in config.items()]
    out = subprocess.run(args, input=np.asarray(actions, np.uint8).tobytes(),
                         capture_output=True, check=True, timeout=60).stdout
    size = int(np.prod(shape))
    view = memoryview(out)
    at = 0

    def take(n: int) -> bytes:
        nonlocal at
        chunk = bytes(view[at:at + n])
        at += n
        return chunk

    first = np.frombuffer(take(copies * size), np.uint8).reshape((copies,) + shape)
    steps = []
    for _ in range(len(actions)):
        obs = np.frombuffer(take(copies * size), np.uint8).reshape((copies,) + shape)
        ended = np.frombuffer(take(copies), np.uint8)
        finals = {int(i): np.frombuffer(take(size), np.uint8).reshape(shape)
                  for i in np.flatnonzero(ended)}
        steps.append((obs, finals))
    assert at == len(out), "trailing bytes in the library's trace"
    return first, steps


class MemoryObservationTest(unittest.TestCase):
    def test_single_env_gets_the_library_bytes_and_the_shape(self) -> None:
        rng = np.random.default_rng(3)
        with SvcEnv(address(), seed=41, collision="bump", **CONFIG) as env:
            self.assertEqual(env.observation_space.shape, SHAPE)
            # The client's layout from svc.proto's descriptors is the server's.
            self.assertEqual(memory_planes(3), SHAPE[0])
            self.assertEqual(env.server_spec.config.observation, pb.OBSERVATION_MODE_MEMORY)
            self.assertEqual(env.server_spec.config.memory_levels, 3)
            obs, _ = env.reset()
            got = [obs.copy()]
            actions = []
            for _ in range(80):
                action = int(rng.integers(4)) if len(actions) < 70 else STOP
                actions.append(action)
                obs, _, terminated, truncated, _ = env.step(action)
                got.append(obs.copy())
                if terminated or truncated:
                    break
        self.assertTrue(terminated or truncated)
        first, steps = library_trace(1, 41, "disabled", dict(CONFIG, collision="bump"),
                                     np.array(actions, np.uint8).reshape(-1, 1))
        np.testing.assert_array_equal(got[0], first[0])
        for t, (want, _) in enumerate(steps):
            np.testing.assert_array_equal(got[t + 1], want[0], err_msg=f"step {t + 1}")

    def test_the_compass_planes_are_the_library_bytes(self) -> None:
        config = dict(CONFIG, memory_compass=1)
        shape = (6 * 3 + 12, 9, 9)
        rng = np.random.default_rng(5)
        with SvcEnv(address(), seed=43, collision="bump", **config) as env:
            self.assertEqual(env.observation_space.shape, shape)
            self.assertEqual(memory_planes(3, compass=True), shape[0])
            self.assertEqual(env.server_spec.config.memory_compass, 1)
            obs, _ = env.reset()
            got = [obs.copy()]
            actions = [int(a) for a in rng.integers(4, size=50)]  # max_steps is 60
            for action in actions:
                obs, _, terminated, truncated, _ = env.step(action)
                got.append(obs.copy())
                self.assertFalse(terminated or truncated)
        first, steps = library_trace(1, 43, "disabled", dict(config, collision="bump"),
                                     np.array(actions, np.uint8).reshape(-1, 1), shape)
        np.testing.assert_array_equal(got[0], first[0])
        for t, (want, _) in enumerate(steps):
            np.testing.assert_array_equal(got[t + 1], want[0], err_msg=f"step {t + 1}")
        # The compass's distances are a path's length: at least one move when there is dirt.
        self.assertTrue(any(o[6 * 3 + 2 + 4, 0, 0] >= 1 for o in got))

    def test_vector_env_same_step_final_observations_carry_the_memory(self) -> None:
        copies = 4
        rng = np.random.default_rng(8)
        actions = rng.integers(4, size=(150, copies)).astype(np.uint8)
        actions[rng.random(actions.shape) < 0.02] = STOP
        first, steps = library_trace(copies, 500, "same_step", CONFIG, actions)
        finals = 0
        with SvcVectorEnv(address(), copies, seed=500, autoreset_mode="same_step",
                          **CONFIG) as envs:
            self.assertEqual(envs.single_observation_space.shape, SHAPE)
            obs, _ = envs.reset()
            np.testing.assert_array_equal(obs, first)
            for t, (want, want_finals) in enumerate(steps):
                obs, _, terminated, truncated, infos = envs.step(actions[t])
                np.testing.assert_array_equal(obs, want, err_msg=f"step {t + 1}")
                ended = set(np.flatnonzero(terminated | truncated).tolist())
                self.assertEqual(ended, set(want_finals))
                for i in ended:
                    np.testing.assert_array_equal(infos["final_obs"][i], want_finals[i])
                finals += len(ended)
        self.assertGreaterEqual(finals, 2 * copies)

    def test_level_0_is_the_window_and_the_summaries_are_constant(self) -> None:
        radius, side = 2, 5
        small = dict(height=16, width=16, view_radius=radius, collision="bump")
        with SvcEnv(address(), seed=9, observation="memory", memory_levels=1, **small) as memory, \
                SvcEnv(address(), seed=9, observation="cells", frames=1, **small) as cells:
            m, _ = memory.reset()
            c, _ = cells.reset()
            for action in [2, 2, 3, 3, 1, 0, 3, 3, 2, 2, 2, 0]:
                level0 = m[:6]
                self.assertTrue(set(np.unique(level0)) <= {0, 255})
                np.testing.assert_array_equal(level0.sum(axis=0, dtype=np.int64),
                                              np.full((side, side), 255))
                # Cell kind k reads as plane k + 1 (plane 0 is UNKNOWN); the robot is VISITED.
                window = c[0].astype(np.int64) + 1
                window[radius, radius] = pb.MEMORY_KIND_VISITED
                np.testing.assert_array_equal(level0.argmax(axis=0), window)
                for plane in (6, 7):
                    self.assertEqual(len(np.unique(m[plane])), 1)
                m, *_ = memory.step(action)
                c, *_ = cells.step(action)

    def test_bad_memory_levels_is_an_error_naming_the_field(self) -> None:
        for levels in (0, 6):
            with self.assertRaises(InvalidArgumentError) as caught:
                SvcEnv(address(), height=12, width=12, observation="memory",
                       memory_levels=levels)
            self.assertEqual(caught.exception.field, "config.memory_levels")
        with self.assertRaises(InvalidArgumentError) as caught:
            SvcEnv(address(), observation="memory", memory_levels="four")
        self.assertEqual(caught.exception.field, "config.memory_levels")


if __name__ == "__main__":
    unittest.main()
