"""What ``altl validate`` and ``altl evaluate`` check beyond loading: what only the table can tell.

A task can load and still not run: a tile placed off the table, a scene too wide to park, or
expectations so narrow that no stack the simulated teacher builds settles inside them. These are
found here, before any trial, as ``Problem``s naming the field (``actions[1].expectations``), which
the caller turns into ``file:line`` with the task file's source marks.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from altl.core.domain import Domain, SceneObject, Task
from altl.core.validation import Problem
from altl.errors import InputError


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


@dataclass
class CheckReport:
    """``altl validate``'s findings on one file.

    Attributes:
        problems: what makes the task unable to run (each one is an error, located by the caller).
    """

    path: Path
    kind: str  # task | domain
    name: str
    facts: list[str] = field(default_factory=list)
    stack: list[SettledAction] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    problems: list[Problem] = field(default_factory=list)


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


def settle_task(task: Task, objects: list[SceneObject] | None = None) -> list[SettledAction]:
    """Place the canonical stack (or ``objects``, for the first actions) at each action's expected
    mean and report where each settles.

    Raises:
        InputError: a tile of the stack would lie off the table (``runnable_problems`` names it).
    """
    from altl.world.table import Table

    table = Table(task.domain, ())
    out = []
    for action, obj in zip(task.actions, objects or canonical_objects(task), strict=False):
        e = action.expectation
        p = table.place(obj, e.mean)
        out.append(SettledAction(action.label, task.domain.describe(obj), e.mean, e.std, p.settled))
    return out


def _with_tiles(domain: Domain, values: tuple[str, ...], n: int) -> tuple[SceneObject, ...]:
    """``n`` objects whose tile geometries are those of ``values`` in turn (other attributes: their first value)."""
    first = {a: vs[0] for a, vs in domain.attributes}
    return tuple(domain.make_object(first | {domain.tile_by: values[k % len(values)]}).with_id(k + 1)
                 for k in range(n))


def _at(point: tuple[float, float]) -> str:
    """``(x, z)`` to 0.01 cm, never ``-0.00``."""
    return f"({round(point[0], 2) + 0.0:.2f}, {round(point[1], 2) + 0.0:.2f})"


def _fits(domain: Domain, objects: tuple[SceneObject, ...]) -> bool:
    from altl.world.table import Table

    try:
        Table(domain, objects)
    except InputError:
        return False
    return True


def runnable_problems(task: Task, accept_radius: float, scene_objects: int = 0) -> list[Problem]:
    """What stops ``task`` from running although it loaded, each at the field to change.

    Args:
        task: a loaded task.
        accept_radius: the ``accept_radius`` option in force: how many std (Mahalanobis) from an
            expectation's mean a settled tile may be for the simulated teacher to accept it.
        scene_objects: the ``scene_objects`` option in force: a random scene that cannot be parked
            even of the narrowest tiles is a problem.
    """
    from altl.world.table import Table

    problems: list[Problem] = []
    for name, objects in task.scenes.items():
        try:
            Table(task.domain, objects)
        except InputError as e:
            problems.append(Problem(("scenes", name), f"scene {name!r}: {e.message}"))
    d = task.domain
    if scene_objects > task.n_actions and not _fits(d, _with_tiles(d, d.values(d.tile_by), scene_objects)):
        problems.append(Problem(("options", "scene_objects"), f"a random scene of {scene_objects} objects does not "
                                f"fit on the table: a typical draw, every {d.tile_by} in equal shares, is too wide to "
                                "park beside the stack"))
    empty = Table(task.domain, ())
    left, right = empty.extent_cm
    for i, (action, obj) in enumerate(zip(task.actions, canonical_objects(task), strict=True)):
        half = task.domain.tile(obj).width_cm / 2
        x = action.expectation.mean[0]
        if x - half < left or x + half > right:
            problems.append(Problem(("actions", i, "expectations", "mean"),
                                    f"{action.label}: x = {x:g} cm puts the {task.domain.describe(obj)} off the "
                                    f"table, which spans {left:g} to {right:g} cm"))
    for n, demo in enumerate(task.demonstrations):
        for k, step in enumerate(demo):
            half = task.domain.tile(step.obj).width_cm / 2
            if step.at is not None and (step.at[0] - half < left or step.at[0] + half > right):
                problems.append(Problem(("demonstrations", n, k),
                                        f"x = {step.at[0]:g} cm puts the {task.domain.describe(step.obj)} off "
                                        f"the table, which spans {left:g} to {right:g} cm"))
    if problems:
        return problems
    for i, s in enumerate(settle_task(task)):
        # The stack's height is fixed by the tiles and x settles where it is aimed: a stack aimed at
        # the means that settles farther than accept_radius std from them is never accepted, however
        # often the teacher tries (a z std of 1e-300 made it try for minutes).
        if s.distance > accept_radius:
            problems.append(Problem(("actions", i, "expectations"),
                                    f"{s.label}: the stack settles at {_at(s.settled)} cm, "
                                    f"{s.distance:.3g} std from the expected ({s.expected[0]:g}, {s.expected[1]:g}) "
                                    f"(std {s.std[0]:g}, {s.std[1]:g}); the simulated teacher accepts at most "
                                    f"{accept_radius:g} std (accept_radius), so it could never demonstrate this task"))
    return problems


def _domain_facts(domain: Domain, allow_empty: bool = False) -> list[str]:
    attrs = ", ".join(f"{a} ({len(v)})" for a, v in domain.attributes)
    return [f"attributes: {attrs}", f"hypotheses per action: {domain.hypothesis_count(allow_empty):,}"]


def check_loaded(path: Path, loaded: Domain | Task, accept_radius: float | None = None) -> CheckReport:
    """The report on a loaded task or domain file; for a task, settle its canonical stack.

    ``accept_radius`` defaults to the task's own option (or the default); ``report.problems`` lists
    what would stop the task from running, and the stack is settled only when there is none.
    """
    if isinstance(loaded, Domain):
        return CheckReport(Path(path), "domain", loaded.name, _domain_facts(loaded))
    from altl.core.options import task_options

    task, options = loaded, task_options(loaded)
    report = CheckReport(Path(path), "task", task.name, _domain_facts(task.domain, options.allow_empty))
    report.facts.append(f"actions: {task.n_actions}; demonstrations: {len(task.demonstrations)}; "
                        f"scenes: {', '.join(task.scenes) or 'none (random)'}")
    if accept_radius is None:
        accept_radius = options.accept_radius
    report.problems = runnable_problems(task, accept_radius, options.scene_objects)
    if report.problems:
        return report
    report.stack = settle_task(task)
    for s in report.stack:
        if s.distance > 1.0:
            report.warnings.append(
                f"{s.label}: expectation mean ({s.expected[0]:g}, {s.expected[1]:g}) is "
                f"{s.distance:.1f} std from where the canonical stack settles "
                f"{_at(s.settled)}"
            )
    report.warnings += _other_geometries(task, accept_radius, options.demo_objects)
    d, n = task.domain, max(options.scene_objects, task.n_actions)
    widest = max(d.tiles, key=lambda v: d.tiles[v].width_cm)
    if not _fits(d, _with_tiles(d, (widest,), n)):
        report.warnings.append(f"a random scene of {n} objects may not fit on the table when it draws many "
                               f"{d.tile_by} {widest} tiles (a trial that draws one stops with an error)")
    return report


def _other_geometries(task: Task, accept_radius: float, demo_objects: str) -> list[str]:
    """Per action, the tile geometries its criteria allow that would settle outside its accepted region in
    the canonical stack: the simulated teacher never accepts such an object there, so a demonstration it
    draws one for fails (``demo_objects`` keep: the run stops) or is drawn again (redraw)."""
    d, canonical, found = task.domain, canonical_objects(task), []
    for i, action in enumerate(task.actions):
        if d.tile_by in action.criteria.as_mapping(d):
            continue  # the criteria fix the geometry: the canonical stack has tested it
        tried = d.object_values(canonical[i])[d.tile_by]
        for value in (v for v in d.values(d.tile_by) if v != tried):
            other = d.make_object(d.object_values(canonical[i]) | {d.tile_by: value})
            try:
                placed = settle_task(task, [*canonical[:i], other])[-1]
            except InputError:
                continue  # off the table: runnable_problems's part
            if placed.distance > accept_radius:
                then = ("the simulated teacher then draws other objects for its demonstration" if demo_objects ==
                        "redraw" else "a run whose simulated demonstration draws one stops there (--set "
                        "demo_objects=redraw draws other objects instead)")
                found.append(f"{action.label}: an object of {d.tile_by} {value} meets its criteria but settles "
                             f"at {_at(placed.settled)}, outside what the simulated teacher accepts; {then}")
    return found
