"""Statistics over several training runs, after Agarwal et al. (NeurIPS 2021, "Deep RL at the
Edge of the Statistical Precipice"): the interquartile mean, stratified bootstrap intervals,
the probability of improvement and performance profiles.

Every function takes score matrices of shape (runs, maps): one row per training run (a
training seed; a baseline that does not train has one row), one column per held-out map,
the same maps in the same order for every agent. Only numpy is needed."""

import numpy as np

# The 2,000 resamples the paper uses: the percentile interval's ends are then within about
# 0.4 % of probability of the exact bootstrap's (the standard error of a 2.5 % quantile).
BOOTSTRAP_RESAMPLES = 2000
# One fixed seed for every interval: the same scores give the same intervals on every run,
# whatever the order in which agents and metrics are summarized.
BOOTSTRAP_SEED = 20211206
CONFIDENCE = 0.95


def _matrix(scores):
    m = np.asarray(scores, dtype=float)
    if m.ndim == 1:
        m = m[None, :]
    if m.ndim != 2 or m.size == 0:
        raise ValueError(f"scores must be a non-empty (runs, maps) matrix, not shape {m.shape}")
    return m


def _scores(scores):
    """scores as an array of (..., runs, maps): a list of one run's scores is one row; a
    leading axis is a batch of bootstrap resamples."""
    a = np.asarray(scores, dtype=float)
    return a[None, :] if a.ndim == 1 else a


def _scalar(x):
    return float(x) if np.ndim(x) == 0 else x


# The statistics below reduce the last two axes (runs, maps) and keep any leading one, so
# that a whole batch of bootstrap resamples is summarized at once.

def mean(scores):
    return _scalar(_scores(scores).mean(axis=(-2, -1)))


def iqm(scores):
    """The interquartile mean: the mean of the middle half of all scores pooled, after
    cutting floor(n/4) of them from each end (scipy.stats.trim_mean's 0.25 rule): robust to
    a few outlying runs or maps, unlike the mean, and less wasteful than the median."""
    a = _scores(scores)
    x = np.sort(a.reshape(*a.shape[:-2], -1), axis=-1)
    n = x.shape[-1]
    if n == 0:
        return float("nan")
    cut = n // 4
    return _scalar(x[..., cut:n - cut].mean(axis=-1))


def run_means(scores):
    """Each training run's mean over the maps: the spread across training seeds."""
    return _matrix(scores).mean(axis=1)


def stratified_resample(scores, rng, resamples=None):
    """Bootstrap resamples of a (runs, maps) matrix: for every map on its own, as many runs as
    there are, drawn with replacement from that map's runs. Maps are never mixed: the stratum
    is the map. One resample (runs, maps), or `resamples` of them (resamples, runs, maps)."""
    m = _matrix(scores)
    shape = m.shape if resamples is None else (resamples, *m.shape)
    rows = rng.integers(0, m.shape[0], size=shape)
    return m[rows, np.arange(m.shape[1])]


def bootstrap_distribution(statistic, *matrices, resamples=BOOTSTRAP_RESAMPLES,
                           seed=BOOTSTRAP_SEED, batch=500):
    """statistic(*resampled matrices) for each of `resamples` stratified resamples (each
    matrix resampled on its own), as an array (resamples, ...). The statistic must take a
    leading batch axis, as the ones of this module do."""
    ms = [_matrix(m) for m in matrices]
    rng = np.random.default_rng(seed)
    parts = []
    for start in range(0, resamples, batch):
        n = min(batch, resamples - start)
        parts.append(np.asarray(statistic(*[stratified_resample(m, rng, n) for m in ms])))
    return np.concatenate(parts, axis=0)


def interval(statistic, *matrices, resamples=BOOTSTRAP_RESAMPLES, seed=BOOTSTRAP_SEED,
             confidence=CONFIDENCE):
    """(point estimate, low, high): the statistic of the matrices as they are, and the
    percentile interval of its stratified bootstrap distribution. With one run per map there
    is nothing to resample: the interval is the point (say so where it is shown)."""
    ms = [_matrix(m) for m in matrices]
    point = statistic(*ms)
    if all(m.shape[0] == 1 for m in ms):
        return point, point, point  # every resample would be the matrices themselves
    dist = bootstrap_distribution(statistic, *matrices, resamples=resamples, seed=seed)
    tail = 100 * (1 - confidence) / 2
    low, high = np.percentile(dist, [tail, 100 - tail], axis=0)
    return point, _scalar(low), _scalar(high)


def probability_of_improvement(x, y):
    """P(X > Y): the chance that a run of X scores higher than a run of Y on a map drawn at
    random from the held-out maps (ties count one half), i.e. the Mann-Whitney U statistic
    of each map's runs, normalized, averaged over the maps."""
    x, y = _scores(x), _scores(y)
    if x.shape[-1] != y.shape[-1]:
        raise ValueError(f"X has {x.shape[-1]} maps, Y {y.shape[-1]}: the same maps are needed")
    a, b = x[..., :, None, :], y[..., None, :, :]
    wins = (a > b) + 0.5 * (a == b)
    return _scalar(wins.mean(axis=(-3, -2)).mean(axis=-1))


def performance_profile(scores, taus):
    """For each threshold tau, the share of (run, map) scores above it: the run-score
    distribution (every run has the same maps, so this is also the mean over runs of the
    share of maps above tau)."""
    a = _scores(scores)
    flat = np.sort(a.reshape(-1, a.shape[-2] * a.shape[-1]), axis=-1)
    taus = np.asarray(taus, dtype=float)
    shares = np.stack([1.0 - np.searchsorted(row, taus, side="right") / row.size
                       for row in flat])
    return shares.reshape(*a.shape[:-2], taus.size)
