"""The maximum-total assignment of actions to objects, in plain Python.

The learner pairs a handful of actions with a dozen objects once per iteration. ``scipy.optimize``'s
``linear_sum_assignment`` would do it, but importing ``scipy.optimize`` costs about half a second, paid
again by every worker process; at this size a Python loop takes tens of microseconds. This is the same
algorithm as scipy's (the shortest augmenting path method of Crouse, 2016, as scipy implements it),
with the same order of floating-point operations and the same tie-breaking, so it returns the same
assignment as ``linear_sum_assignment(m, maximize=True)``, bit for bit and tie for tie (tested).
"""

from __future__ import annotations

import math
from collections.abc import Sequence


def max_assignment(weights: Sequence[Sequence[float]]) -> list[int]:
    """The column given to each row so that the total weight is largest, each column used at most once.

    Args:
        weights: a rows × columns matrix of finite numbers with rows ≤ columns.

    Returns:
        for each row, in order, the index of its column.

    Raises:
        ValueError: more rows than columns, or a weight that is not finite.
    """
    nr = len(weights)
    if nr == 0:
        return []
    nc = len(weights[0])
    if nr > nc:
        raise ValueError(f"more rows ({nr}) than columns ({nc})")
    cost = [[-float(w) for w in row] for row in weights]  # maximising is minimising the negated weights
    if any(not math.isfinite(c) or len(row) != nc for row in cost for c in row):
        raise ValueError("every weight must be a finite number, and every row as long as the first")
    u = [0.0] * nr
    v = [0.0] * nc
    col4row = [-1] * nr
    row4col = [-1] * nc
    path = [-1] * nc
    for cur in range(nr):
        shortest = [math.inf] * nc
        in_rows = [False] * nr
        in_cols = [False] * nc
        # The columns still to scan, last first: a constant matrix then gets the identity assignment.
        remaining = list(range(nc - 1, -1, -1))
        min_val = 0.0
        i = cur
        sink = -1
        while sink == -1:
            in_rows[i] = True
            index, lowest = -1, math.inf
            row, ui = cost[i], u[i]
            for it, j in enumerate(remaining):
                r = min_val + row[j] - ui - v[j]
                if r < shortest[j]:
                    path[j] = i
                    shortest[j] = r
                # Among equally short paths prefer one that ends at a free column.
                if shortest[j] < lowest or (shortest[j] == lowest and row4col[j] == -1):
                    lowest = shortest[j]
                    index = it
            min_val = lowest
            j = remaining[index]
            if row4col[j] == -1:
                sink = j
            else:
                i = row4col[j]
            in_cols[j] = True
            remaining[index] = remaining[-1]
            remaining.pop()
        u[cur] += min_val
        for r_ in range(nr):
            if in_rows[r_] and r_ != cur:
                u[r_] += min_val - shortest[col4row[r_]]
        for c_ in range(nc):
            if in_cols[c_]:
                v[c_] -= min_val - shortest[c_]
        j = sink
        while True:  # augment along the path back to the current row
            i = path[j]
            row4col[j] = i
            col4row[i], j = j, col4row[i]
            if i == cur:
                break
    return col4row
