"""The table as a ``foxglove.SceneUpdate`` message, so Foxglove's 3D panel draws a session.

The side view's (x, z) in cm maps to Foxglove's (x, 0, z) in metres in the frame ``world``; a
tile's roll about the view axis becomes a rotation about y. Each message carries the whole table;
the first one after the table is cleared also deletes every entity drawn before, so the tiles of
an earlier execution do not stay in the 3D panel. The writer stamps entities and deletions with
the message's log time (``stamped``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace
from typing import Protocol

from altl.core.domain import Domain, SceneObject
from altl.core.tiles import TileState
from altl.files.messages import (
    Color,
    CubePrimitive,
    KeyValuePair,
    Pose,
    Quat,
    SceneEntity,
    SceneEntityDeletion,
    SceneUpdateMsg,
    Time,
    Vec3,
)


class TableView(Protocol):
    """What the message reads of the table, live or a snapshot: its tiles and its parked objects."""

    @property
    def parked(self) -> Sequence[tuple[SceneObject, float, float]]: ...

    def tiles(self) -> Sequence[TileState]: ...

_GREY = "#9a9a9a"
_TABLE_COLOR = "#8c6d46"
_CM = 0.01
_TABLE_MARGIN_CM = 5.0  # table top beyond the outermost tile, either side
_TABLE_DEPTH_CM = 30.0  # the table's extent along y, which the side view does not show
_DELETE_ALL = 1  # foxglove.SceneEntityDeletion type ALL (0 is MATCHING_ID)


def _color(hex_color: str | None, alpha: float = 1.0) -> Color:
    h = (hex_color or _GREY).lstrip("#")
    r, g, b = (int(h[i : i + 2], 16) / 255 for i in (0, 2, 4))
    return Color(r, g, b, alpha)


def _cube(x_cm: float, z_cm: float, angle_rad: float, w_cm: float, t_cm: float, color: Color,
          depth_cm: float | None = None) -> CubePrimitive:
    """A box centred at (x, 0, z) cm, ``w`` wide, ``t`` thick and ``depth`` (default ``w``) deep."""
    half = -angle_rad / 2
    return CubePrimitive(
        pose=Pose(Vec3(x_cm * _CM, 0.0, z_cm * _CM), Quat(y=math.sin(half), w=math.cos(half))),
        size=Vec3(w_cm * _CM, (w_cm if depth_cm is None else depth_cm) * _CM, t_cm * _CM),
        color=color,
    )


def _entity(id: str, cubes: list[CubePrimitive], meta: dict[str, str]) -> SceneEntity:
    return SceneEntity(
        timestamp=Time(),
        frame_id="world",
        id=id,
        lifetime=Time(),
        frame_locked=False,
        metadata=[KeyValuePair(k, v) for k, v in meta.items()],
        cubes=cubes,
    )


def _describe(domain: Domain, obj: SceneObject) -> dict[str, str]:
    return {"object": domain.describe(obj), "id": "" if obj.id is None else str(obj.id)}


def table_extent_cm(domain: Domain, table: TableView) -> tuple[float, float]:
    """x of the drawn table top's two ends: the assembly spot (0), every parked object and every
    tile, with a margin."""
    ends = [0.0]
    for obj, x, _ in table.parked:
        w = domain.tile(obj).width_cm / 2
        ends += [x - w, x + w]
    for t in table.tiles():
        ends += [t.x - t.width_cm / 2, t.x + t.width_cm / 2]
    return min(ends) - _TABLE_MARGIN_CM, max(ends) + _TABLE_MARGIN_CM


def table_message(domain: Domain, table: TableView, iteration: int, *, cleared: bool = False) -> SceneUpdateMsg:
    """Every tile on the table, the parked objects and the table top, as one SceneUpdate.

    ``cleared``: the table was cleared since the last message, so everything drawn before is deleted
    first. Timestamps are 0 here; the writer stamps them with the log time.
    """
    left, right = table_extent_cm(domain, table)
    entities = [
        _entity(
            "table",
            [_cube((left + right) / 2, domain.surface_cm - 0.5, 0.0, right - left, 1.0, _color(_TABLE_COLOR),
                   depth_cm=_TABLE_DEPTH_CM)],
            {"iteration": str(iteration)},
        )
    ]
    for k, t in enumerate(table.tiles()):
        cube = _cube(t.x, t.z, t.angle_rad, t.width_cm, t.thickness_cm, _color(domain.color(t.obj)))
        entities.append(_entity(f"placed-{k}", [cube], _describe(domain, t.obj)))
    for obj, x, z in table.parked:
        tile = domain.tile(obj)
        cube = _cube(x, z, 0.0, tile.width_cm, tile.thickness_cm, _color(domain.color(obj), 0.6))
        entities.append(_entity(f"parked-{obj.id}", [cube], _describe(domain, obj)))
    deletions = [SceneEntityDeletion(Time(), _DELETE_ALL, "")] if cleared else []
    return SceneUpdateMsg(deletions=deletions, entities=entities)


def stamped(message: SceneUpdateMsg, log_ns: int) -> SceneUpdateMsg:
    """``message`` with every entity and deletion stamped ``log_ns`` (ns since the epoch)."""
    at = Time(log_ns // 1_000_000_000, log_ns % 1_000_000_000)
    return SceneUpdateMsg(deletions=[replace(d, timestamp=at) for d in message.deletions],
                          entities=[replace(e, timestamp=at) for e in message.entities])
