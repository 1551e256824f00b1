"""The pose of a placed tile: what the table reports of it, a snapshot keeps and a drawing reads."""

from __future__ import annotations

from dataclasses import dataclass

from altl.core.domain import SceneObject


@dataclass(frozen=True)
class TileState:
    """The current pose of a placed tile, for drawing and for the session's table snapshot.

    Attributes:
        obj: the object the tile stands for.
        x: centre x in cm.
        z: centre z (height) in cm.
        angle_rad: tilt, counter-clockwise, in radians.
        width_cm: the tile's width.
        thickness_cm: the tile's thickness (height when flat).
    """

    obj: SceneObject
    x: float
    z: float
    angle_rad: float
    width_cm: float
    thickness_cm: float
