"""A whole stack settled at once on a fresh table: where a task's canonical stack really settles."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from altl.core.domain import Domain, SceneObject, Task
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


@dataclass(frozen=True)
class SettledAction:
    """One action of the canonical stack: the object used and where it settled vs. expected."""

    label: str
    object_text: str
    expected: tuple[float, float]
    std: tuple[float, float]
    settled: tuple[float, float]

    @property
    def distance(self) -> float:
        """Mahalanobis distance of the expectation mean from the settled point."""
        dx = (self.settled[0] - self.expected[0]) / self.std[0]
        dz = (self.settled[1] - self.expected[1]) / self.std[1]
        return (dx * dx + dz * dz) ** 0.5

    def shown_distance(self, decimals: int, limit: float) -> str:
        """``distance`` to ``decimals`` places, or to as many more as it takes to show it beyond ``limit``
        when it is: 2.004 std past a limit of 2 is "2.004", not a "2.00" that reads as within it."""
        for places in range(decimals, 18):
            text = f"{self.distance:.{places}f}"
            if not self.distance > limit or float(text) > limit:
                return text
        return repr(self.distance)


def canonical_objects(task: Task) -> list[SceneObject]:
    """The task's first demonstration, or per action the first object (in value order) meeting
    its criteria."""
    if task.demonstrations:
        return [step.obj for step in task.demonstrations[0]]
    d = task.domain
    return [
        d.make_object({a: a_values[0] for a, a_values in d.attributes} | action.criteria.as_mapping(d))
        for action in task.actions
    ]


def settle_task(task: Task, objects: list[SceneObject] | None = None,
                points: list[tuple[float, float] | None] | None = None) -> list[SettledAction]:
    """Place the canonical stack (or ``objects``, for the first actions) at each action's expected
    mean (or at its ``points`` that are not None) and report where each settles.

    Raises:
        InputError: a tile of the stack would lie off the table (``runnable_problems`` names it).
    """
    table = Table(task.domain, ())
    out = []
    for i, (action, obj) in enumerate(zip(task.actions, objects or canonical_objects(task), strict=False)):
        e = action.expectation
        at = points[i] if points is not None else None
        p = table.place(obj, e.mean if at is None else at)
        out.append(SettledAction(action.label, task.domain.describe(obj), e.mean, e.std, p.settled))
    return out


def shown_point(point: tuple[float, float]) -> str:
    """``(x, z)`` to 0.01 cm, never ``-0.00``."""
    return f"({round(point[0], 2) + 0.0:.2f}, {round(point[1], 2) + 0.0:.2f})"
