"""What the table reports of one pick-and-place: where the object was placed and where it settled."""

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
