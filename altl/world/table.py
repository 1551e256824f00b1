"""The physical table: a 2-D side view simulated with pymunk.

``x`` is horizontal and ``z`` is height, both in cm (``altl.world.physics`` has the constants). Every
object is a flat box (a tile) whose width and thickness the domain gives; its shape attribute is only
drawn. Placing an object releases a new box just above the commanded point and steps the physics at a
fixed time step until everything is at rest (``altl.world.rest`` says when): the settled centre is what
the robot observes. Whether a tile stays on the stack or tips off is decided by the physics, never by
a rule.

Importing this module imports pymunk; nothing outside ``altl.world`` needs it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import pymunk

from altl.core.domain import Domain, SceneObject, Tile
from altl.core.tiles import TileState
from altl.errors import InputError
from altl.world.outline import highest_over
from altl.world.parking import park
from altl.world.physics import GRAVITY_CM_S2, TABLE_HALF_WIDTH_CM, box_corners, new_space, new_tile
from altl.world.placement import Placement
from altl.world.rest import RULES, RestRule

DROP_GAP_CM = 0.3
"""Height above its support at which a tile is released. Small, because pymunk has no continuous
collision detection: a tile must never fall far enough to pass through another in one step."""

SLOP_FRACTION = 0.01
"""``collision_slop`` as a fraction of the thinnest tile: pymunk's default (0.1) is meant for pixels."""

MAX_FALL_DISPLACEMENT = 0.5
"""The fastest fall allowed moves at most this fraction of the thinnest tile in one step; a
commanded point higher than that allows above its support is released lower (see ``max_drop_cm``)."""


@dataclass
class _Placed:
    """Bookkeeping of one placed tile: its object, geometry, pymunk body and shape, and the shape's
    corners in the body's frame."""

    obj: SceneObject
    tile: Tile
    body: pymunk.Body
    shape: pymunk.Poly
    corners: tuple[pymunk.Vec2d, ...]


class Table:
    """The table top, the objects parked on it, and the tiles placed at the assembly spot.

    Parked objects are only drawn: they are not in the physics space, so they can neither be knocked
    over nor fall. Placing an object adds a new body, as if another copy of the object were taken.

    Args:
        domain: gives each object's tile and the height of the table top (``surface_cm``).
        scene: the objects parked on the table, in order.
        assembly_x_cm: x of the assembly spot, where stacks are built.
        dt_s: the fixed physics time step in seconds.
        iterations: pymunk solver iterations per step.
        rest_rule: when a placement has come to rest: ``windowed`` or ``every-step`` (altl 0.1's rule;
            see ``altl.world.rest``). It is the ``rest_rule`` option of the session.

    Attributes:
        parked: ``(object, centre x, centre z)`` in cm of every scene object, for drawing only; it
            never changes (placing takes another copy of the object).
        extent_cm: x of the table top's two ends, in cm; a tile's footprint must lie within it.
        surface_cm: z of the table top, in cm.
        collision_slop_cm: the overlap pymunk tolerates at a contact: a stack of n contacts settles
            up to about n times this lower than the tiles' stacked thicknesses.
        max_drop_cm: the highest release above the support (see ``place``).

    Raises:
        InputError: a bad time step or iteration count, or a scene too large to park on the table.
    """

    _placed: list[_Placed]
    _placements: list[Placement]
    _space: pymunk.Space | None
    _poses: list[float]  # (angle, x, z) of each placed tile, read when the last one settled
    _tiles: tuple[TileState, ...] | None  # what was read of the tiles since they last moved (``_moved``)
    _outlines: dict[int, list[pymunk.Vec2d]]
    _bounds: list[tuple[float, float, float]] | None  # (top, left, right) of each tile's bounding box

    def __init__(
        self,
        domain: Domain,
        scene: Sequence[SceneObject],
        *,
        assembly_x_cm: float = 0.0,
        dt_s: float = 1 / 240,
        iterations: int = 30,
        rest_rule: RestRule = "windowed",
    ) -> None:
        if not (math.isfinite(dt_s) and dt_s > 0):
            raise InputError(f"the physics time step must be positive, got {dt_s} s")
        if iterations < 1:
            raise InputError(f"the solver needs at least one iteration, got {iterations}")
        if rest_rule not in RULES:
            raise InputError(f"unknown rest rule {rest_rule!r} (known: {', '.join(RULES)})")
        if not math.isfinite(assembly_x_cm):
            raise InputError(f"the assembly spot must be a finite x, got {assembly_x_cm}")
        self.domain = domain
        self.scene: tuple[SceneObject, ...] = tuple(scene)
        self.assembly_x_cm = float(assembly_x_cm)
        self.dt_s = float(dt_s)
        self.iterations = int(iterations)
        self.rest_rule: RestRule = rest_rule
        self._rest = RULES[rest_rule]
        self.surface_cm = float(domain.surface_cm)
        thinnest = min(t.thickness_cm for t in domain.tiles.values())
        self.collision_slop_cm = SLOP_FRACTION * thinnest
        # v·dt must stay below the thinnest tile (no tunnelling): a fall from height h reaches
        # v = sqrt(2 g h), so cap h where v·dt is MAX_FALL_DISPLACEMENT of the thinnest tile.
        fastest_cm_s = MAX_FALL_DISPLACEMENT * thinnest / self.dt_s
        self.max_drop_cm = max(DROP_GAP_CM, fastest_cm_s**2 / (2 * GRAVITY_CM_S2))

        self.extent_cm: tuple[float, float] = (
            self.assembly_x_cm - TABLE_HALF_WIDTH_CM,
            self.assembly_x_cm + TABLE_HALF_WIDTH_CM,
        )
        self.parked: list[tuple[SceneObject, float, float]] = park(domain, self.scene, self.assembly_x_cm,
                                                                  self.extent_cm)

        self.reset()

    # -- placing --------------------------------------------------------------------------------
    def support_cm(self, x0_cm: float, x1_cm: float) -> float:
        """The highest point of the table or of any placed tile above ``[x0_cm, x1_cm]``, in cm.

        Exact for tilted tiles too (the tile's outline is clipped to the interval), not a bounding box.
        """
        best = self.surface_cm
        if self._bounds is None:  # read once per placement (the teacher's tries ask again)
            self._bounds = [(bb.top, bb.left, bb.right) for bb in (p.shape.bb for p in self._placed)]
        bounds = self._bounds
        for k in reversed(range(len(bounds))):  # the top of a stack first: it usually sets ``best``
            # The bounding box (pymunk's, from the same corners) skips, exactly, every tile that lies
            # beside the interval or entirely below the best so far: most of a stack.
            top, left, right = bounds[k]
            if top <= best or right < x0_cm or left > x1_cm:
                continue
            high = highest_over(self._outline(k), x0_cm, x1_cm)
            if high is not None and high > best:
                best = high
        return best

    def _outline(self, k: int) -> list[pymunk.Vec2d]:
        """Tile ``k``'s corners on the table, read once per placement (the teacher's tries ask again)."""
        if k not in self._outlines:
            self._outlines[k] = [self._placed[k].body.local_to_world(v) for v in self._placed[k].corners]
        return self._outlines[k]

    def place(self, obj: SceneObject, target: tuple[float, float]) -> Placement:
        """Pick a copy of ``obj``, release it at ``target`` and let the physics settle.

        The tile is released flat with its centre at x = ``target[0]`` and its bottom at the higher
        of ``target[1]`` − thickness/2 and the support below its footprint, plus ``DROP_GAP_CM``; a
        commanded point more than ``max_drop_cm`` above the support is released at that height.
        Then the space is stepped at ``dt_s`` until everything is at rest by the table's ``rest_rule``
        (or ``MAX_STEPS`` is reached).

        Args:
            obj: the object to place; it stays parked (another copy of it is placed).
            target: the commanded centre (x, z), in cm.

        Returns:
            the placement, with the settled centre of the new tile.

        Raises:
            InputError: the target is not a finite point, or the tile would not lie on the table.
        """
        x, z = float(target[0]), float(target[1])
        if not (math.isfinite(x) and math.isfinite(z)):
            raise InputError(f"a placement target must be a finite point, got ({x}, {z})")
        tile = self.domain.tile(obj)
        half = tile.width_cm / 2
        left, right = self.extent_cm
        if x - half < left or x + half > right:
            raise InputError(
                f"x = {x:g} cm puts the tile off the table, which spans {left:g} to {right:g} cm"
            )
        support = self.support_cm(x - half, x + half)
        bottom = min(max(z - tile.thickness_cm / 2, support), support + self.max_drop_cm) + DROP_GAP_CM

        body, shape = new_tile(tile, (x, bottom + tile.thickness_cm / 2))
        if self._space is None:  # the first tile since a reset (see ``reset``)
            self._space = new_space(self.extent_cm, self.surface_cm, self.iterations, self.collision_slop_cm)
        (space := self._space).add(body, shape)
        self._placed.append(_Placed(obj=obj, tile=tile, body=body, shape=shape, corners=box_corners(tile)))

        steps, self._poses = self._rest(space, [p.body for p in self._placed], self.dt_s)
        self._moved()
        angle, settled_x, settled_z = self._poses[-3:]  # the new tile's, as the rest rule last read them
        placement = Placement(
            obj=obj,
            commanded=(x, z),
            settled=(float(settled_x), float(settled_z)),
            angle_rad=float(angle),
            steps=steps,
        )
        self._placements.append(placement)
        return placement

    # -- state ----------------------------------------------------------------------------------
    @property
    def placements(self) -> tuple[Placement, ...]:
        """Every placement since the table was built or last reset, in order."""
        return tuple(self._placements)

    def tiles(self) -> list[TileState]:
        """The current poses of all placed tiles, in the order they were placed."""
        if self._tiles is None:
            poses = self._poses  # nothing moved since the rest rule read them, as the last tile settled
            self._tiles = tuple(
                TileState(obj=p.obj, x=float(poses[3 * k + 1]), z=float(poses[3 * k + 2]),
                          angle_rad=float(poses[3 * k]), width_cm=p.tile.width_cm, thickness_cm=p.tile.thickness_cm)
                for k, p in enumerate(self._placed)
            )
        return list(self._tiles)

    def reset(self) -> None:
        """Take every placed tile away: the table is as it was built, with only the parked scene."""
        # A new space rather than removing bodies: pymunk's shape ids and contact caches carry over
        # in a used space, and a fresh one makes every execution after a reset bit-identical to one
        # on a new table. It is built at the next placement: a table reset or copied before any (a
        # session's own table before its demonstrations, which are given on a copy) never needs one.
        self._placed, self._placements, self._space, self._poses = [], [], None, []
        self._moved()

    def _moved(self) -> None:
        """Forget what was read of the tiles (they moved or went): it is read again when asked for."""
        self._tiles, self._outlines, self._bounds = None, {}, None

    def copy(self) -> Table:
        """An independent what-if copy, whose future placements settle exactly as this table's would.

        The copy replays this table's placements on a new table. Deep-copying the pymunk space would
        be faster (≈2 ms) but is not faithful: the space's contact cache is not copied, and the next
        placement on such a copy settled 6e-3 cm away from the same one on the original.
        """
        twin = Table(
            self.domain,
            self.scene,
            assembly_x_cm=self.assembly_x_cm,
            dt_s=self.dt_s,
            iterations=self.iterations,
            rest_rule=self.rest_rule,
        )
        for placement in self._placements:
            twin.place(placement.obj, placement.commanded)
        return twin

    def take_back_last(self) -> None:
        """Undo the last placement: afterwards the table is bit for bit as if it had never been made.

        Only replaying keeps that promise (removing the body would leave its contacts in pymunk's
        cache), so this costs a replay of the placements before it. Nothing happens on an empty table.
        """
        kept = self._placements[:-1]
        self.reset()
        for placement in kept:
            self.place(placement.obj, placement.commanded)

    def __deepcopy__(self, memo: dict[int, object]) -> Table:
        # copy.deepcopy of a Table (e.g. inside another object) must be as faithful as copy().
        return self.copy()
