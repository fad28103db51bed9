"""The statistics over training runs (scripts/compare/aggregates.py) against values worked out
by hand: the interquartile mean, the stratified bootstrap (what it resamples, its
distribution and percentile interval), the probability of improvement and the performance
profile; and the report's tables built from them. Run with Debian's /usr/bin/python3."""

import os
import sys
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(HERE)), "scripts"))

from compare import aggregates as A  # noqa: E402
from compare import report  # noqa: E402


class InterquartileMean(unittest.TestCase):
    def test_the_middle_half(self):
        # 8 scores: 2 cut at each end, the mean of 3, 4, 5, 6.
        self.assertEqual(A.iqm([8, 1, 7, 2, 6, 3, 5, 4]), 4.5)
        # 5 scores: floor(5/4) = 1 cut at each end, the mean of 1, 2, 3; the outlier is gone.
        self.assertEqual(A.iqm([100, 0, 1, 2, 3]), 2.0)
        # The runs of a (runs, maps) matrix are pooled: 1, 2, 3, 100 -> the mean of 2 and 3.
        self.assertEqual(A.iqm([[1, 100], [2, 3]]), 2.5)
        # Fewer than 4 scores cut nothing.
        self.assertEqual(A.iqm([1, 2, 6]), 3.0)
        self.assertEqual(A.iqm([7]), 7.0)

    def test_a_batch_of_matrices(self):
        batch = np.array([[[8, 1, 7, 2], [6, 3, 5, 4]], [[0, 0, 0, 0], [1, 1, 1, 1]]])
        np.testing.assert_array_equal(A.iqm(batch), [4.5, 0.5])
        np.testing.assert_array_equal(A.mean(batch), [4.5, 0.5])


class StratifiedBootstrap(unittest.TestCase):
    def test_each_map_resamples_its_own_runs(self):
        # Map 0's runs score 0 and 1, map 1's 10 and 11: a resample never moves a score to
        # another map, and draws each map's runs on their own (not whole runs): the run that
        # scored 0 on map 0 is paired with either of map 1's.
        m = [[0, 10], [1, 11]]
        rs = A.stratified_resample(m, np.random.default_rng(1), resamples=400)
        self.assertEqual(rs.shape, (400, 2, 2))
        self.assertTrue(set(np.unique(rs[:, :, 0])) <= {0, 1})
        self.assertTrue(set(np.unique(rs[:, :, 1])) <= {10, 11})
        pairs = {(a, b) for r in rs for a, b in r}
        self.assertEqual(pairs, {(0, 10), (0, 11), (1, 10), (1, 11)})

    def test_the_distribution_and_interval_of_a_mean(self):
        # One map, 3 runs scoring 0, 0, 3: a resample's mean is k with k ~ Binomial(3, 1/3),
        # P = 8/27, 12/27, 6/27, 1/27 for k = 0..3.
        m = [[0], [0], [3]]
        dist = A.bootstrap_distribution(A.mean, m, resamples=20000)
        for k, p in enumerate([8 / 27, 12 / 27, 6 / 27, 1 / 27]):
            self.assertAlmostEqual(np.mean(dist == k), p, delta=0.01)
        # The 95 % percentile interval: P(mean <= 0) = 0.30 > 0.025, so the low end is 0;
        # P(mean <= 2) = 26/27 = 0.963 < 0.975, so the high end is 3. At 90 % the high end
        # is the 95th percentile, and 0.963 > 0.95: 2.
        self.assertEqual(A.interval(A.mean, m), (1.0, 0.0, 3.0))
        self.assertEqual(A.interval(A.mean, m, confidence=0.9), (1.0, 0.0, 2.0))

    def test_one_run_has_nothing_to_resample(self):
        m = [[0.2, 0.4, 0.9]]
        self.assertEqual(A.interval(A.mean, m), (0.5, 0.5, 0.5))

    def test_a_fixed_seed_gives_the_same_interval(self):
        m = np.random.default_rng(7).random((4, 30))
        self.assertEqual(A.interval(A.iqm, m), A.interval(A.iqm, m))
        low, high = A.interval(A.iqm, m)[1:]
        self.assertNotEqual(A.interval(A.iqm, m, seed=1)[1:], (low, high))
        self.assertLess(low, A.iqm(m))
        self.assertGreater(high, A.iqm(m))
        self.assertGreaterEqual(A.BOOTSTRAP_RESAMPLES, 2000)

    def test_run_means(self):
        np.testing.assert_array_equal(A.run_means([[0, 1], [2, 4]]), [0.5, 3.0])


class ProbabilityOfImprovement(unittest.TestCase):
    def test_hand_computed(self):
        # Map 0: X's runs 1 and 3 against Y's 2: (0 + 1) / 2 = 0.5.
        # Map 1: X's runs 2 and 4 against Y's 2: a tie counts 1/2, (0.5 + 1) / 2 = 0.75.
        x, y = [[1, 2], [3, 4]], [[2, 2]]
        self.assertEqual(A.probability_of_improvement(x, y), 0.625)
        self.assertEqual(A.probability_of_improvement(y, x), 0.375)
        self.assertEqual(A.probability_of_improvement([[1]], [[1]]), 0.5)
        with self.assertRaisesRegex(ValueError, "the same maps"):
            A.probability_of_improvement([[1, 2]], [[1]])

    def test_interval(self):
        # X's two runs score 0 and 1 on the one map, Y 0.5: a resample of X's runs gives
        # P = 0 (both 0, probability 1/4), 0.5 (1/2) or 1 (1/4): the interval spans [0, 1].
        self.assertEqual(A.interval(A.probability_of_improvement, [[0], [1]], [[0.5]]),
                         (0.5, 0.0, 1.0))


class PerformanceProfile(unittest.TestCase):
    def test_share_above_each_threshold(self):
        # Above 0: all four; above 0.5: only 0.9 (0.5 itself is not above); above 0.9: none.
        np.testing.assert_array_equal(A.performance_profile([0.1, 0.5, 0.9, 0.5], [0, 0.5, 0.9]),
                                      [1.0, 0.25, 0.0])
        # Two runs of two maps pool their scores.
        np.testing.assert_array_equal(A.performance_profile([[0.1, 0.5], [0.9, 0.5]], [0.4]),
                                      [0.75])

    def test_bands(self):
        point, low, high = A.interval(lambda m: A.performance_profile(m, [0.5]), [[0], [1]])
        np.testing.assert_array_equal((point, low, high), ([0.5], [0.0], [1.0]))


def rows_of(agent, train_seed, scores):
    """Rows as report.read_eval_csv makes them: one map per score, seeds 100, 101, ..."""
    return [{"agent": agent, "train_seed": train_seed, "episode": i, "seed": str(100 + i),
             "dirt_cleaned": s, "efficiency": s / 2} for i, s in enumerate(scores)]


class Tables(unittest.TestCase):
    def test_robust_summary_of_made_up_runs(self):
        rows = (rows_of("greedy", "", [0.2, 0.2]) + rows_of("a2c", 1, [0.1, 0.2])
                + rows_of("a2c", 10001, [0.3, 0.4]))
        robust = report.robust_summary(rows, ["greedy", "a2c"])
        a2c = robust["agents"]["a2c"]
        self.assertEqual(a2c["runs"], [1, 10001])
        self.assertAlmostEqual(a2c["dirt_cleaned"]["mean"][0], 0.25)
        self.assertAlmostEqual(a2c["dirt_cleaned"]["iqm"][0], 0.25)  # the middle 0.2, 0.3
        self.assertEqual([s for s, _ in a2c["dirt_cleaned"]["run_means"]], [1, 10001])
        np.testing.assert_allclose([v for _, v in a2c["dirt_cleaned"]["run_means"]],
                                   [0.15, 0.35])
        # Map 0: 0.1 and 0.3 against 0.2 -> 0.5; map 1: 0.2 (a tie) and 0.4 -> 0.75.
        self.assertAlmostEqual(robust["improvement"]["a2c"]["dirt_cleaned"][0], 0.625)
        self.assertNotIn("greedy", robust["improvement"])
        text = report.robust_markdown(robust)
        self.assertIn("| greedy | 1 | 0.200 | 0.200 | – |", text)
        self.assertIn("0.150 (seed 1) – 0.350 (seed 10001)", text)
        self.assertIn("| a2c | 2 | 0.62 [", text)

    def test_runs_on_other_maps_are_an_error(self):
        other = rows_of("a2c", 10001, [0.3, 0.4])
        for r in other:
            r["seed"] = str(int(r["seed"]) + 1)
        with self.assertRaisesRegex(report.ReportError, "other maps"):
            report.robust_summary(rows_of("a2c", 1, [0.1, 0.2]) + other, ["a2c"])

    def test_without_greedy_there_is_no_improvement_table(self):
        robust = report.robust_summary(rows_of("a2c", 1, [0.1, 0.2]), ["a2c"])
        self.assertEqual(robust["improvement"], {})
        self.assertNotIn("P(", report.robust_markdown(robust))


if __name__ == "__main__":
    unittest.main()
