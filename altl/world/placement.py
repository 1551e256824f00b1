"""What the table reports: one placement and where it settled, and the pose of a placed tile."""

from __future__ import annotations

from dataclasses import dataclass

from altl.core.domain import SceneObject


@dataclass(frozen=True)
class Placement:
    """One pick-and-place on the table.

    Attributes:
        obj: the object placed (a fresh copy of it: scene objects may be used many times).
        commanded: the point (x, z) in cm the robot was told to place the object's centre at.
        settled: where the object's centre came to rest, (x, z) in cm: what the robot observes.
        angle_rad: the settled tilt of the tile, counter-clockwise, in radians (0 is flat).
        steps: physics steps until everything was at rest; ``altl.world.rest.MAX_STEPS`` means it was cut
            off.
    """

    obj: SceneObject
    commanded: tuple[float, float]
    settled: tuple[float, float]
    angle_rad: float
    steps: int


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
