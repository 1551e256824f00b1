"""The table's edges: whether a tile released at x lies on the table, and the nearest x where it does.

``Table.place`` refuses a point whose tile would overhang an end of the table. The simulated teacher
and the robot ask here first: a teacher's draw off the table is a draw that failed (another is
drawn), and the robot commanded past an edge puts the tile at the edge.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from altl.core.domain import SceneObject

if TYPE_CHECKING:
    from altl.world.table import Table


def on_table(table: Table, obj: SceneObject, x: float) -> bool:
    """Whether ``obj`` released with its centre at ``x`` lies on ``table`` (``Table.place``'s own test)."""
    half = table.domain.tile(obj).width_cm / 2
    left, right = table.extent_cm
    return not (x - half < left or x + half > right)


def onto_table(table: Table, obj: SceneObject, x: float) -> float:
    """``x``, or the nearest x that puts ``obj`` on ``table`` when ``x`` is off it."""
    if on_table(table, obj, x):
        return x
    half = table.domain.tile(obj).width_cm / 2
    left, right = table.extent_cm
    edge = left + half if x < left + half else right - half
    while not on_table(table, obj, edge):  # a rounding step past the edge: one step back onto it
        edge = math.nextafter(edge, (left + right) / 2)
    return edge
