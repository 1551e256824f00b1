"""What a plug-in teacher's demonstration must hold, field by field, before the session uses it.

A ``Demonstration`` is the table it ended on, one ``Placement`` per action and one ``TableSnapshot``
after each. The loop teaches the learner with each placement's object and settled point, records
the commanded and settled points, and draws the snapshots; a wrong field there (an object coded
outside the domain, a point that is not finite, a snapshot that is a string) would fail deep inside
the learner or the recorder, as altl's own error or as one blamed on the task. ``problem`` finds the
first such field and says which it is (``placements[0].obj.codes``) and what it must be.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from typing import Any

from altl.core.domain import Domain, SceneObject
from altl.core.plugins import shown
from altl.core.tiles import TileState
from altl.teachers.protocol import Demonstration, TableSnapshot
from altl.world.placement import Placement
from altl.world.table import Table

Found = Iterator[str]  # what is wrong, as "field: what it must be"


def problem(demo: Demonstration, domain: Domain, actions: int) -> str | None:
    """What is wrong with ``demo`` for a task of ``actions`` actions in ``domain``, or ``None``."""
    return next(_problems(demo, domain, actions), None)


def _problems(demo: Demonstration, domain: Domain, actions: int) -> Found:
    if not isinstance(demo.table, Table):
        yield f"its table is {shown(demo.table)}, not a Table"
        return
    if demo.table.domain != domain:
        yield "its table is one of another domain than the task's"
    for field in ("placements", "snapshots"):
        if not isinstance(getattr(demo, field), (tuple, list)):
            yield f"{field} is {shown(getattr(demo, field))}, not a tuple"
            return
    steps = (len(demo.placements), len(demo.snapshots))
    if steps != (actions, actions):
        yield f"it has {steps[0]} placements and {steps[1]} snapshots, the task has {actions} actions"
    for k, placement in enumerate(demo.placements):
        yield from _placement(f"placements[{k}]", placement, domain)
    for k, snapshot in enumerate(demo.snapshots):
        yield from _snapshot(f"snapshots[{k}]", snapshot, domain)


def _placement(at: str, p: object, domain: Domain) -> Found:
    if not isinstance(p, Placement):
        yield f"{at} is {shown(p)}, not a Placement"
        return
    yield from _object(f"{at}.obj", p.obj, domain)
    yield from _point(f"{at}.commanded", p.commanded)
    yield from _point(f"{at}.settled", p.settled)
    yield from _numbers(at, p, ("angle_rad",))
    if isinstance(p.steps, bool) or not isinstance(p.steps, int) or p.steps < 0:
        yield f"{at}.steps is {shown(p.steps)}: physics steps, a whole number of at least 0"


def _snapshot(at: str, s: object, domain: Domain) -> Found:
    if not isinstance(s, TableSnapshot):
        yield f"{at} is {shown(s)}, not a TableSnapshot"
        return
    yield from _each(f"{at}.placed", s.placed, lambda here, t: _tile(here, t, domain))
    yield from _each(f"{at}.parked", s.parked, lambda here, p: _parked(here, p, domain))


def _tile(at: str, t: object, domain: Domain) -> Found:
    if not isinstance(t, TileState):
        yield f"{at} is {shown(t)}, not a TileState"
        return
    yield from _object(f"{at}.obj", t.obj, domain)
    yield from _numbers(at, t, ("x", "z", "angle_rad"))
    yield from _numbers(at, t, ("width_cm", "thickness_cm"), positive=True)


def _parked(at: str, p: object, domain: Domain) -> Found:
    if not isinstance(p, tuple) or len(p) != 3:
        yield f"{at} is {shown(p)}, not a tuple (object, x, z)"
        return
    yield from _object(f"{at}[0]", p[0], domain)
    yield from _point(f"{at}[1:]", p[1:])


def _object(at: str, obj: object, domain: Domain) -> Found:
    if not isinstance(obj, SceneObject):
        yield f"{at} is {shown(obj)}, not a SceneObject"
        return
    codes = obj.codes
    if not isinstance(codes, tuple) or len(codes) != domain.n_attributes:
        yield (f"{at}.codes is {shown(codes)}: a tuple of one value index for each of the domain's "
               f"{domain.n_attributes} attributes")
        return
    for (attribute, values), code in zip(domain.attributes, codes, strict=True):
        if isinstance(code, bool) or not isinstance(code, int) or not 0 <= code < len(values):
            yield (f"{at}.codes is {shown(codes)}: the {attribute} index {shown(code)} is not from 0 to "
                   f"{len(values) - 1}")
            return
    if obj.id is not None and (isinstance(obj.id, bool) or not isinstance(obj.id, int)):
        yield f"{at}.id is {shown(obj.id)}: None or a whole number (the object's id in the scene)"


def _point(at: str, point: object) -> Found:
    if not (isinstance(point, tuple) and len(point) == 2 and all(_finite(v) for v in point)):
        yield f"{at} is {shown(point)}: a tuple of two finite numbers (x, z) in cm"


def _numbers(at: str, record: object, names: tuple[str, ...], positive: bool = False) -> Found:
    for name in names:
        value = getattr(record, name)
        if not _finite(value) or (positive and value <= 0):
            yield f"{at}.{name} is {shown(value)}: a finite number{' above 0' if positive else ''}"


def _each(at: str, items: object, check: Callable[[str, Any], Found]) -> Found:
    if not isinstance(items, (tuple, list)):
        yield f"{at} is {shown(items)}, not a tuple"
        return
    for k, item in enumerate(items):
        yield from check(f"{at}[{k}]", item)


def _finite(value: object) -> bool:
    """A finite number as a session file records one (an int or a float, not a bool)."""
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
