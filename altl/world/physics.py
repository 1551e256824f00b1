"""The physical constants of the table and the pymunk space and bodies built from them.

``x`` is horizontal and ``z`` is height, both in cm; gravity is 981 cm/s² downwards. Every object is
a flat box (a tile) whose width and thickness the domain gives.
"""

from __future__ import annotations

from functools import lru_cache

import pymunk

from altl.core.domain import Tile

GRAVITY_CM_S2 = 981.0
"""Standard gravity in the table's units."""

DENSITY_G_CM2 = 1.0
"""Mass per unit side-view area; one value for every tile, so only the area sets a tile's mass."""

FRICTION = 0.8
"""Coulomb friction of every contact (tile on tile, tile on table), roughly wood on wood."""

TABLE_HALF_WIDTH_CM = 500.0
"""The table top reaches this far either side of the assembly spot. Its size is fixed, not fitted to
the scene: the length of the table's segment changes settled points in their last bits, and a scene
(which is only drawn) must not change the physics."""

FLOOR_DROP_CM = 100.0
"""The room floor lies this far below the table top: a safety net for a tile that falls off the table,
which would otherwise fall for ever and keep every later placement from coming to rest."""


def new_space(
    extent_cm: tuple[float, float], surface_cm: float, iterations: int, collision_slop_cm: float
) -> pymunk.Space:
    """An empty space with the table top and the floor in it.

    Args:
        extent_cm: x of the table top's two ends, in cm.
        surface_cm: z of the table top, in cm.
        iterations: pymunk solver iterations per step.
        collision_slop_cm: the overlap pymunk tolerates at a contact, in cm.
    """
    space = pymunk.Space()
    space.gravity = (0.0, -GRAVITY_CM_S2)
    space.iterations = iterations
    space.collision_slop = collision_slop_cm
    # BASELINE is the default in pymunk 7.4, but a later version may switch to AUTO (SIMD), whose
    # contact order differs bit-wise: pin it so settled points stay reproducible.
    space.solver_mode = pymunk.SolverMode.BASELINE
    left, right = extent_cm
    # Thick segments, with their top face where the surface should be, so that nothing can pass
    # through them in one step; a segment's radius rounds its ends, which lie far from any stack.
    top_radius = 5.0
    static = space.static_body  # (read once: pymunk's property builds it on the first read, then looks it up)
    top = pymunk.Segment(static, (left, surface_cm - top_radius), (right, surface_cm - top_radius),
                         top_radius)
    floor_radius = 20.0
    floor_z = surface_cm - FLOOR_DROP_CM - floor_radius
    floor = pymunk.Segment(
        static,
        (left - 2 * TABLE_HALF_WIDTH_CM, floor_z),
        (right + 2 * TABLE_HALF_WIDTH_CM, floor_z),
        floor_radius,
    )
    for segment in (top, floor):
        segment.friction = FRICTION
        segment.elasticity = 0.0
    space.add(top, floor)
    return space


def new_tile(tile: Tile, centre: tuple[float, float]) -> tuple[pymunk.Body, pymunk.Poly]:
    """A flat box body of ``tile``'s size with its centre at ``centre`` (x, z) in cm, not yet in a space."""
    mass = DENSITY_G_CM2 * tile.width_cm * tile.thickness_cm
    size = (tile.width_cm, tile.thickness_cm)
    body = pymunk.Body(mass, pymunk.moment_for_box(mass, size))
    body.position = centre
    # radius=0: a Poly's radius would add to the box's size.
    shape = pymunk.Poly.create_box(body, size, radius=0.0)
    shape.friction = FRICTION
    shape.elasticity = 0.0
    return body, shape


@lru_cache(maxsize=64)
def box_corners(tile: Tile) -> tuple[pymunk.Vec2d, ...]:
    """The corners of ``new_tile``'s shape for ``tile``, in the body's frame (pymunk's own order):
    the same for every tile of that size, so read from pymunk once."""
    return tuple(pymunk.Poly.create_box(None, (tile.width_cm, tile.thickness_cm), radius=0.0).get_vertices())
