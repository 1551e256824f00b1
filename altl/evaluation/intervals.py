"""Confidence intervals for shares of runs (the Wilson score interval)."""

from __future__ import annotations

import math

Z95 = 1.959963984540054  # the two-sided 95 % normal quantile


def wilson(successes: int, n: int, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval of a share ``successes / n`` (95 % by default).

    Unlike the normal approximation it stays inside [0, 1] and is sensible at 0 and n successes,
    where most shares of "runs correct" lie.
    """
    if n <= 0:
        return (0.0, 1.0)
    p = successes / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    # Rounding must not put the share outside its own interval (at 0 or n successes).
    return (max(0.0, min(p, centre - half)), min(1.0, max(p, centre + half)))
