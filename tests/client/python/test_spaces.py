"""The stand-in spaces behave as Gymnasium's do (gymnasium is not in Debian 12)."""

from __future__ import annotations

import unittest

import numpy as np

from svc_client import HAVE_GYMNASIUM
from svc_client.spaces import Box, Discrete, MultiDiscrete, make_box, make_discrete


class DiscreteTest(unittest.TestCase):
    def test_sample_covers_exactly_the_range(self) -> None:
        space = Discrete(5)
        space.seed(0)
        seen = {int(space.sample()) for _ in range(500)}
        self.assertEqual(seen, {0, 1, 2, 3, 4})
        self.assertEqual(space.n, 5)
        self.assertEqual(space.shape, ())

    def test_contains_takes_integers_in_range_only(self) -> None:
        space = Discrete(5)
        for x in (0, 4, np.int64(3), np.uint8(2), np.array(1)):
            self.assertTrue(space.contains(x), repr(x))
        for x in (5, -1, 2.0, "1", True, np.array([1]), None):
            self.assertFalse(space.contains(x), repr(x))

    def test_seed_makes_samples_reproducible(self) -> None:
        a, b = Discrete(5), Discrete(5)
        a.seed(7)
        b.seed(7)
        self.assertEqual([int(a.sample()) for _ in range(20)], [int(b.sample()) for _ in range(20)])

    def test_mask_limits_samples(self) -> None:
        space = Discrete(5, seed=1)
        mask = np.array([0, 1, 0, 1, 0], dtype=np.int8)
        self.assertEqual({int(space.sample(mask)) for _ in range(100)}, {1, 3})


class BoxTest(unittest.TestCase):
    def test_attributes_and_samples_of_a_uint8_box(self) -> None:
        space = Box(0, 5, (2, 3, 3), np.uint8, seed=0)
        self.assertEqual(space.shape, (2, 3, 3))
        self.assertEqual(space.dtype, np.uint8)
        self.assertEqual(space.low.shape, (2, 3, 3))
        self.assertTrue(np.all(space.high == 5))
        samples = np.stack([space.sample() for _ in range(200)])
        self.assertEqual(samples.dtype, np.uint8)
        self.assertEqual((int(samples.min()), int(samples.max())), (0, 5), "high is inclusive")
        self.assertTrue(space.contains(samples[0]))

    def test_contains_checks_shape_bounds_and_dtype(self) -> None:
        space = Box(0, 5, (2, 2), np.uint8)
        self.assertTrue(space.contains(np.full((2, 2), 5, np.uint8)))
        self.assertFalse(space.contains(np.full((2, 2), 6, np.uint8)))
        self.assertFalse(space.contains(np.zeros((2, 3), np.uint8)))
        self.assertFalse(space.contains(np.zeros((2, 2), np.float64)))


class MultiDiscreteTest(unittest.TestCase):
    def test_sample_and_contains(self) -> None:
        space = MultiDiscrete([5, 5, 5], seed=0)
        sample = space.sample()
        self.assertEqual(sample.shape, (3,))
        self.assertTrue(space.contains(sample))
        self.assertFalse(space.contains([5, 0, 0]))
        self.assertFalse(space.contains([0, 0]))


class FactoryTest(unittest.TestCase):
    def test_factories_give_gymnasium_spaces_when_installed_else_stand_ins(self) -> None:
        if HAVE_GYMNASIUM:  # pragma: no cover
            import gymnasium
            self.assertIsInstance(make_discrete(5), gymnasium.spaces.Discrete)
        else:
            self.assertIsInstance(make_discrete(5), Discrete)
            self.assertIsInstance(make_box(0, 255, (4, 11, 11)), Box)


if __name__ == "__main__":
    unittest.main()
