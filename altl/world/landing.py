"""Where a tile released flat will come to rest, without running the physics, when that is certain
enough to predict: it lands flat on one flat face with its centre well inside that face's ends.

The simulated teacher uses it to skip the points it would never release a tile at (one that would
tip off the stack, or settle outside the accepted region) and places only the rest for real.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from altl.core.domain import Tile

if TYPE_CHECKING:
    from altl.world.table import Table

OVERHANG_MARGIN_CM = 0.5
"""A tile's centre must lie this far inside the ends of the face below it to be predicted to stay, or
a quarter of the face's width when that is less (a face 1 cm wide or narrower had no such point)."""

FLAT_RAD = 1e-3
"""A face tilted more than this is not predicted on (a tile on it may slide)."""

SAME_HEIGHT_CM = 0.05
"""Faces within this of the highest support under a footprint count as supporting it too."""

SINK_PER_CONTACT_CM = 0.06
"""How much lower than the stacked thicknesses a tile may settle per contact below it: pymunk lets
each contact overlap by up to its collision slop, and the rest test stops while the last overlap is
still being pushed out."""


def flat_landing(table: Table, tile: Tile, x_cm: float) -> float | None:
    """The z (cm) of the centre of a ``tile`` released flat at ``x_cm`` once it rests flat on the
    stack, before any sinking into the slop; ``None`` when that cannot be predicted: the support
    is tilted, made of several faces, or ends nearer the centre than ``OVERHANG_MARGIN_CM`` (see there).
    """
    half = tile.width_cm / 2
    support = table.support_cm(x_cm - half, x_cm + half)
    if support <= table.surface_cm:
        return table.surface_cm + tile.thickness_cm / 2
    faces = [
        s for s in table.tiles()
        if abs(s.z + s.thickness_cm / 2 - support) < SAME_HEIGHT_CM
        and s.x - s.width_cm / 2 < x_cm + half and x_cm - half < s.x + s.width_cm / 2
    ]
    if len(faces) != 1:
        return None
    face = faces[0]
    if abs(face.angle_rad) > FLAT_RAD:
        return None
    margin = min(OVERHANG_MARGIN_CM, face.width_cm / 4)
    inside = face.x - face.width_cm / 2 + margin <= x_cm <= face.x + face.width_cm / 2 - margin
    return support + tile.thickness_cm / 2 if inside else None
