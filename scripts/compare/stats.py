"""Mean and 95 % confidence interval of a sample, with Student's t (no SciPy needed)."""

import math

# Two-sided 95 % critical values of Student's t for 1..30 degrees of freedom.
_T975 = [
    12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
    2.201, 2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
    2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042,
]
_Z975 = 1.959963984540054


def t_critical_95(df):
    """The 0.975 quantile of Student's t with df degrees of freedom."""
    if df < 1:
        return float("nan")
    if df <= len(_T975):
        return _T975[df - 1]
    # Cornish-Fisher expansion around the normal quantile: within 1e-4 beyond 30 df.
    z, n = _Z975, float(df)
    return (z + (z**3 + z) / (4 * n) + (5 * z**5 + 16 * z**3 + 3 * z) / (96 * n**2)
            + (3 * z**7 + 19 * z**5 + 17 * z**3 - 15 * z) / (384 * n**3))


def mean_ci95(values):
    """(mean, half width of the 95 % interval, n). One value has no interval: half is nan."""
    xs = [float(v) for v in values if v is not None and not math.isnan(float(v))]
    n = len(xs)
    if n == 0:
        return float("nan"), float("nan"), 0
    mean = math.fsum(xs) / n
    if n == 1:
        return mean, float("nan"), 1
    var = math.fsum((x - mean) ** 2 for x in xs) / (n - 1)
    return mean, t_critical_95(n - 1) * math.sqrt(var / n), n
