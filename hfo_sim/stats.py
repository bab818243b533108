"""Interval estimates shared by the benchmarks, the keeper harness and the report."""

from __future__ import annotations

import math

from hfo_sim.checks import is_int

#: z of the two-sided 95% normal interval, scipy.stats.norm.ppf(0.975).
Z95 = 1.959963984540054


def wilson_interval(k: int, n: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion k/n (default 95%; Wilson, 1927), clipped to [0, 1].

    ``(p + z²/2n ± z sqrt(p(1-p)/n + z²/4n²)) / (1 + z²/n)`` with p = k/n.
    """
    if not (is_int(k) and is_int(n)):
        raise TypeError(f"k and n must be ints, got {type(k).__name__} and {type(n).__name__}")
    if n < 1 or not 0 <= k <= n:
        raise ValueError(f"wilson_interval needs n >= 1 and 0 <= k <= n, got k={k}, n={n}")
    p = k / n
    z2 = z * z
    den = 1.0 + z2 / n
    centre = (p + z2 / (2 * n)) / den
    half = z / den * math.sqrt(p * (1.0 - p) / n + z2 / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)
