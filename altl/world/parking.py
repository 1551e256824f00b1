"""Where a scene's objects are parked: side by side on the table top, beside the stack."""

from __future__ import annotations

from collections.abc import Sequence

from altl.core.domain import Domain, SceneObject
from altl.errors import InputError

PARK_OFFSET_CM = 30.0
"""Parked objects start this far from the assembly spot: to its right, then, when the right side of
the table is full, to its left."""

PARK_GAP_CM = 2.0
"""Gap between neighbouring parked objects."""


def park(domain: Domain, scene: Sequence[SceneObject], assembly_x_cm: float,
         extent_cm: tuple[float, float]) -> list[tuple[SceneObject, float, float]]:
    """Where each scene object is drawn: (object, centre x, centre z), side by side on the top, each
    on the right of the assembly spot while it fits there, else on the left.

    Raises:
        InputError: an object fits on neither side; the message gives the room each side has left,
            not the scene's total width, since the two sides fill apart.
    """
    parked = []
    left, right = extent_cm
    ahead = assembly_x_cm + PARK_OFFSET_CM  # next free x on the right, going right
    behind = assembly_x_cm - PARK_OFFSET_CM  # next free x on the left, going left
    for k, obj in enumerate(scene):
        tile = domain.tile(obj)
        z = domain.surface_cm + tile.thickness_cm / 2
        if ahead + tile.width_cm <= right:
            parked.append((obj, ahead + tile.width_cm / 2, z))
            ahead += tile.width_cm + PARK_GAP_CM
        elif behind - tile.width_cm >= left:
            parked.append((obj, behind - tile.width_cm / 2, z))
            behind -= tile.width_cm + PARK_GAP_CM
        else:
            raise InputError(
                f"a scene of {len(scene)} objects does not fit on the table: they are parked {PARK_GAP_CM:g} cm "
                f"apart on either side of the stack, from {PARK_OFFSET_CM:g} cm beside the assembly spot to the "
                f"table's ends ({(right - left) / 2 - PARK_OFFSET_CM:g} cm a side), and after {k} of them object "
                f"{k + 1} ({domain.describe(obj)}, {tile.width_cm:g} cm wide) finds {max(right - ahead, 0.0):g} cm "
                f"left on the right and {max(behind - left, 0.0):g} cm on the left")
    return parked
