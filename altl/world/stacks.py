"""A whole stack settled at once on a fresh table: where a task's canonical stack really settles."""

from __future__ import annotations

from collections.abc import Sequence

from altl.core.domain import Domain, SceneObject
from altl.world.rest import RestRule
from altl.world.table import Table


def settle_stack(
    domain: Domain, objects: Sequence[SceneObject], x_cm: float = 0.0, rest_rule: RestRule = "windowed"
) -> list[tuple[float, float]]:
    """Stack ``objects`` (bottom first) at ``x_cm`` on a fresh, empty table.

    Each object is commanded to the table surface at ``x_cm``, so it is released just above whatever
    is already there. ``altl validate`` uses this to report where a task's canonical stack settles.

    Returns:
        the settled centre (x, z) of each object, in cm, in the order given.
    """
    table = Table(domain, (), assembly_x_cm=x_cm, rest_rule=rest_rule)
    return [table.place(obj, (x_cm, domain.surface_cm)).settled for obj in objects]
