"""What ``altl validate`` warns of: stacks the simulated teacher may build that settle outside the
expectations, so that a run whose demonstration uses one stops there (or, with ``demo_objects:
redraw``, the teacher draws again).

Every stack is released at the expectation means, as the canonical one (``stacks.settle_task``), but
for a written demonstration's steps with ``at``, released there; the teacher's own release points
spread by the expectations' std, which is not simulated here.
"""

from __future__ import annotations

from altl.core.domain import SceneObject, Task
from altl.errors import InputError
from altl.world.stacks import SettledAction, canonical_objects, settle_task, shown_point


def drift_warnings(task: Task, accept_radius: float, demo_objects: str) -> list[str]:
    """The warnings of this module for ``task`` under the ``accept_radius`` and ``demo_objects`` in force."""
    warned = _other_geometries(task, accept_radius, demo_objects)
    warned += _extreme_stacks(task, accept_radius, demo_objects, warned)
    return warned + _written_demonstrations(task, accept_radius)


def _then(demo_objects: str, what: str) -> str:
    """What a demonstration that draws ``what`` leads to under ``demo_objects``."""
    if demo_objects == "redraw":
        return "the simulated teacher then draws other objects for its demonstration"
    return f"a run whose simulated demonstration draws {what} stops there (--set demo_objects=redraw draws other " \
           "objects instead)"


def _settled(task: Task, objects: list[SceneObject],
             points: list[tuple[float, float] | None] | None = None) -> list[SettledAction] | None:
    """Where the stack of ``objects`` settles (``settle_task``), or None when a tile lies off the table."""
    try:
        return settle_task(task, objects, points)
    except InputError:
        return None  # off the table: runnable_problems's part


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
            stack = _settled(task, [*canonical[:i], other])
            if stack is not None and stack[-1].distance > accept_radius:
                found.append(f"{action.label}: an object of {d.tile_by} {value} meets its criteria but settles "
                             f"at {shown_point(stack[-1].settled)}, outside what the simulated teacher accepts; "
                             f"{_then(demo_objects, 'one')}")
    return found


def _extreme_stacks(task: Task, accept_radius: float, demo_objects: str, warned: list[str]) -> list[str]:
    """The drift of a whole stack: with every action on the thickest tile its criteria allow (and then
    the thinnest), the first action (not warned of already) that settles outside its accepted region.
    Swapping one tile at a time misses it: each thicker tile lifts every one above it, and a
    demonstration drawn from the domain may pick several. The two stacks bound every tile's height."""
    d, canonical, found = task.domain, canonical_objects(task), []
    for word, pick in (("thickest", max), ("thinnest", min)):
        objects = []
        for action, obj in zip(task.actions, canonical, strict=True):
            values = d.object_values(obj)
            if d.tile_by not in action.criteria.as_mapping(d):
                values |= {d.tile_by: pick(d.values(d.tile_by), key=lambda v: d.tiles[v].thickness_cm)}
            objects.append(d.make_object(values))
        stack = None if objects == canonical else _settled(task, objects)  # the canonical one is checked
        for i, s in enumerate(stack or ()):
            if s.distance > accept_radius and not any(w.startswith(f"{s.label}: ") for w in warned):
                used = dict.fromkeys(d.object_values(o)[d.tile_by] for o in objects[: i + 1])
                found.append(f"{s.label}: when it and the actions below it use the {word} tiles their criteria "
                             f"allow ({d.tile_by} {', '.join(used)}), it settles at {shown_point(s.settled)}, "
                             f"outside what the simulated teacher accepts; {_then(demo_objects, 'such a stack')}")
                break
    return found


def _written_demonstrations(task: Task, accept_radius: float) -> list[str]:
    """The task file's demonstrations as written (the first too when a step of it has ``at``: the
    canonical stack releases every tile at its mean): the teacher gives each as written, whatever
    ``demo_objects`` says. A step without ``at`` whose tile settles outside its accepted region stops a
    run that asks for the demonstration; a step with ``at`` is released there and not checked by the
    teacher, so the learner learns from where it settles, however far outside that is."""
    found = []
    for n, demo in enumerate(task.demonstrations):
        if n == 0 and all(step.at is None for step in demo):
            continue  # the canonical stack: checked before (runnable_problems)
        stack = _settled(task, [step.obj for step in demo], [step.at for step in demo])
        for step, s in zip(demo, stack or (), strict=True):
            if s.distance <= accept_radius:
                continue
            if step.at is not None:
                found.append(f"demonstrations[{n}]: {s.label}: the {s.object_text}, released at "
                             f"{shown_point(step.at)} as written, settles at {shown_point(s.settled)}, outside "
                             "what the simulated teacher accepts; the teacher gives it there all the same, and "
                             "the learner learns from where it settles")
                continue
            found.append(f"demonstrations[{n}]: {s.label}: the {s.object_text} settles at "
                         f"{shown_point(s.settled)}, outside what the simulated teacher accepts; the teacher "
                         "gives this demonstration as written, so a run that asks for it stops there")
            break
    return found
