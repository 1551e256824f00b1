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
        if x0 <= ax <= x1:
            best = az if best is None else max(best, az)
        # Where an edge crosses an end of the interval, the outline's height there counts as well.
        for edge_x in (x0, x1):
            if min(ax, bx) < edge_x < max(ax, bx):
                zc = az + (bz - az) * (edge_x - ax) / (bx - ax)
                best = zc if best is None else max(best, zc)
    return best
