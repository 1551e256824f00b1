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
from altl.world.drift import drift_warnings
from altl.world.stacks import SettledAction, canonical_objects, settle_task, shown_point
from altl.world.table import Table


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


def _with_tiles(domain: Domain, values: tuple[str, ...], n: int) -> tuple[SceneObject, ...]:
    """``n`` objects whose tile geometries are those of ``values`` in turn (other attributes: their first value)."""
    first = {a: vs[0] for a, vs in domain.attributes}
    return tuple(domain.make_object(first | {domain.tile_by: values[k % len(values)]}).with_id(k + 1)
                 for k in range(n))


def _fits(domain: Domain, objects: tuple[SceneObject, ...]) -> bool:
    try:
        Table(domain, objects)
    except InputError:
        return False
    return True


def scene_problem(task: Task, name: str) -> Problem | None:
    """Why the task file's scene ``name`` cannot be parked on the table, at its field (``scenes.NAME``,
    which a command locates in the file); ``None`` when it can, or when it is not one of the file's."""
    if name not in task.scenes:
        return None
    try:
        Table(task.domain, task.scenes[name])
    except InputError as e:
        return Problem(("scenes", name), f"scene {name!r}: {e.message}")
    return None


def runnable_problems(task: Task, accept_radius: float, scene_objects: int = 0) -> list[Problem]:
    """What stops ``task`` from running although it loaded, each at the field to change.

    Args:
        task: a loaded task.
        accept_radius: the ``accept_radius`` option in force: how many std (Mahalanobis) from an
            expectation's mean a settled tile may be for the simulated teacher to accept it.
        scene_objects: the ``scene_objects`` option in force: a random scene that cannot be parked
            even of the narrowest tiles is a problem.
    """
    problems = [p for p in (scene_problem(task, name) for name in task.scenes) if p is not None]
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
            off = s.shown_distance(2, accept_radius)
            problems.append(Problem(("actions", i, "expectations"),
                                    f"{s.label}: the stack settles at {shown_point(s.settled)} cm, "
                                    f"{off} std from the expected ({s.expected[0]:g}, {s.expected[1]:g}) "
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
                f"{s.shown_distance(1, 1.0)} std from where the canonical stack settles "
                f"{shown_point(s.settled)}"
            )
    report.warnings += drift_warnings(task, accept_radius, options.demo_objects)
    d, n = task.domain, max(options.scene_objects, task.n_actions)
    widest = max(d.tiles, key=lambda v: d.tiles[v].width_cm)
    if not _fits(d, _with_tiles(d, (widest,), n)):
        report.warnings.append(f"a random scene of {n} objects may not fit on the table when it draws many "
                               f"{d.tile_by} {widest} tiles (a trial that draws one stops with an error)")
    return report
