"""The height of a tile's outline over an interval of x: where the next tile is released."""

from __future__ import annotations

from collections.abc import Sequence

import pymunk


def highest_over(corners: Sequence[pymunk.Vec2d], x0: float, x1: float) -> float | None:
    """The highest z of a convex polygon over ``x0 <= x <= x1``, or None if it lies beside it.

    Args:
        corners: the polygon's corners (x, z) in cm, in order around it.
        x0: the interval's left end, in cm.
        x1: the interval's right end, in cm.
    """
    best: float | None = None
    n = len(corners)
    for i in range(n):
        ax, az = corners[i]
        bx, bz = corners[(i + 1) % n]
        # (Comparisons instead of min/max calls and a loop over the two ends: a placement asks this of
        # every tile under it, and a maximum is the same whichever way it is found.)
        if x0 <= ax <= x1 and (best is None or az > best):
            best = az
        lo, hi = (ax, bx) if ax < bx else (bx, ax)
        # Where an edge crosses an end of the interval, the outline's height there counts as well.
        if lo < x0 < hi:
            zc = az + (bz - az) * (x0 - ax) / (bx - ax)
            if best is None or zc > best:
                best = zc
        if lo < x1 < hi:
            zc = az + (bz - az) * (x1 - ax) / (bx - ax)
            if best is None or zc > best:
                best = zc
    return best
