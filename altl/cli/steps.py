"""A demonstration step as a person types it at ``altl teach``: a scene id (``3``) or a description
in the domain's words (``large green rectangle``), optionally ``@ X`` for the x offset in cm.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence

from altl.core.domain import SceneObject, Task
from altl.errors import InputError
from altl.world.physics import TABLE_HALF_WIDTH_CM


class PlaceRefused(InputError):
    """The object is one of the scene's, but its tile cannot go where the step puts it (off the table,
    over the parked objects): the message says where it can."""


def step_help(example_id: int | None, example: str | None, offered: bool = True) -> str:
    """What a demonstration step may be, with an object of the task's own scene as the example; what
    Enter does when the step ``offered`` an object."""
    described = (f" (e.g. {example}, values in any order and capitals)" if example else
                 " (its values, in any order and capitals)")
    enter = " Enter takes the offered object in brackets;" if offered else ""
    return (
        "A step names the object you put down for this action: its scene id (the number on its tile, "
        f"e.g. {example_id}) or its description{described}. Add '@ X' to put it X cm right of the assembly "
        f"spot (negative: left; the whole tile must lie on the table, which ends {TABLE_HALF_WIDTH_CM:g} cm either "
        f"side, and clear of the objects parked beside the stack), e.g. '{example_id} @ 1.5'. A description "
        "that one parked object fits takes that object (some of its values will do when no other parked "
        f"object has them all); one that none fits, a new one.{enter} u takes the last step back; q ends the "
        "session (it is saved)."
    )


def parse_step(task: Task, by_id: dict[int | None, SceneObject], line: str,
               parked: Sequence[tuple[SceneObject, float, float]] = ()) -> tuple[SceneObject, float]:
    """``3``, ``large green rectangle`` or ``large green rectangle @ 1.5`` → (object, x in cm). The
    offset follows the last ``@``; a line that is an object as a whole (a value ``a@b``) has none. A
    description that exactly one object of the scene (``by_id``) fits is that object, with its id.

    Raises:
        InputError: no object, an ``@`` without a number of cm, an offset at which the object's tile
            would overhang the table's end or overlap the ``parked`` objects, an id not on the table, a
            description the domain does not know or that several objects of the scene fit.
    """
    text, sign, at = line.rpartition("@")
    if not sign:
        return _clear(task, parked, _step_object(task, by_id, line.strip()), 0.0)
    try:
        x = _offset(at)
    except InputError as bad_offset:
        try:
            return _clear(task, parked, _step_object(task, by_id, line.strip()), 0.0)
        except InputError:
            raise bad_offset from None
    try:
        obj = _step_object(task, by_id, text.strip())
    except InputError:
        if "@" in text:
            raise InputError("one '@ X' at most, after the object") from None
        raise
    room = TABLE_HALF_WIDTH_CM - task.domain.tile(obj).width_cm / 2  # the whole tile must lie on the table
    if abs(x) > room:
        where = "is off the table" if abs(x) > TABLE_HALF_WIDTH_CM else "would overhang the table's end"
        raise PlaceRefused(f"at {x:g} cm the {task.domain.describe(obj)} {where} (it is "
                         f"{task.domain.tile(obj).width_cm:g} cm wide): at most {room:g} cm either side of the "
                         "assembly spot")
    return _clear(task, parked, obj, x)


def picked(scene: Iterable[SceneObject], obj: SceneObject, first: bool = False) -> SceneObject:
    """The object of the scene that ``obj`` describes, when exactly one fits (with its id); ``obj``
    itself when none does (a new object of that description is taken). With ``first``, of several
    that fit the first (the task file's own step, offered: any of them is the object it names).

    Raises:
        InputError: several objects of the scene fit (and not ``first``): which one is meant takes its id.
    """
    fits = [o for o in scene if o.codes == obj.codes]
    if len(fits) > 1 and not first:
        raise InputError(f"objects {' and '.join(str(o.id) for o in fits)} on the table both fit that description: "
                         "type the id of the one you mean")
    return fits[0] if fits else obj


def clear_of_parked(task: Task, parked: Sequence[tuple[SceneObject, float, float]], obj: SceneObject,
                    x: float) -> None:
    """Refuse a step whose tile, released at ``x``, would overlap the objects parked beside the stack
    (on each side of the assembly spot, from the first parked object to the last).

    Raises:
        InputError: it would, naming the nearest x on the stack's side where it would not.
    """
    half = task.domain.tile(obj).width_cm / 2
    for side in (1, -1):
        spans = [(px - task.domain.tile(o).width_cm / 2, px + task.domain.tile(o).width_cm / 2)
                 for o, px, _ in parked if (px > 0) == (side > 0)]
        if not spans:
            continue
        lo, hi = min(a for a, _ in spans), max(b for _, b in spans)
        if x - half < hi and x + half > lo:
            limit = f"{_cm(lo - half)} or further left" if side > 0 else f"{_cm(hi + half)} or further right"
            raise PlaceRefused(f"at {x:g} cm the {task.domain.describe(obj)} ({2 * half:g} cm wide) would overlap the "
                             f"objects parked from {_cm(lo)} to {_cm(hi)}: put it at {limit}")


def _cm(value: float) -> str:
    return f"{round(value, 1) + 0.0:g} cm"


def _clear(task: Task, parked: Sequence[tuple[SceneObject, float, float]], obj: SceneObject,
           x: float) -> tuple[SceneObject, float]:
    clear_of_parked(task, parked, obj, x)
    return obj, x


def _offset(text: str) -> float:
    """The x offset in cm written after ``@``: finite, and on the table."""
    if not text.strip():
        raise InputError("'@' needs the x offset in cm after it (e.g. '@ 1.5')")
    if not re.fullmatch(r"\s*[-+]?(?:(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:e[-+]?[0-9]+)?|inf(?:inity)?)\s*", text,
                        re.IGNORECASE):  # as float() reads it, but 1_000 or ٣
        raise InputError(f"{text.strip()!r} is not a number of cm")
    return float(text)  # on the table or not is the object's: its width decides (parse_step)


def _step_object(task: Task, by_id: dict[int | None, SceneObject], text: str) -> SceneObject:
    if not text:
        raise InputError("no object given")
    if text.isascii() and text.isdigit():  # str.isdigit also takes '³', which int() refuses
        obj = by_id.get(int(text))
        if obj is None:
            raise InputError(f"there is no object {text} on the table (ids: {', '.join(map(str, by_id))})")
        return obj
    domain = task.domain
    values = domain.read_values(_in_domain_case(task, text))
    if len(values) == len(domain.names):
        return picked(by_id.values(), domain.make_object(values))
    # some values left out: the parked object that has the others, if only one has them
    fits = [o for o in by_id.values() if all(domain.object_values(o)[a] == v for a, v in values.items())]
    if len(fits) == 1:
        return fits[0]
    left = [a for a in domain.names if a not in values]
    missing = " and ".join([", ".join(left[:-1]), left[-1]] if len(left) > 1 else left)
    if fits:
        raise InputError(f"objects {' and '.join(str(o.id) for o in fits)} on the table are {text!r}: type the id of "
                         f"the one you mean, or its {missing} too")
    raise InputError(f"no object on the table is {text!r}, and a new object needs its {missing} too")


def _in_domain_case(task: Task, text: str) -> str:
    """``text`` with each word that is no value of the domain, but is one value in other capitals
    (``Small`` for ``small``), written as that value: people capitalise, a task file says it exactly."""
    values = {v for _, vs in task.domain.attributes for v in vs}
    folded: dict[str, set[str]] = {}
    for value in values:
        folded.setdefault(value.casefold(), set()).add(value)
    alike = {word: folded.get(word.casefold(), set()) for word in text.split() if word not in values}
    return " ".join(min(alike[word]) if len(alike.get(word, ())) == 1 else word for word in text.split())


def written_like(task: Task, scene: Sequence[SceneObject]) -> tuple[int | None, str | None]:
    """A parked object's id and a description of one that reads back as that object (in a domain
    whose attributes share values a description may not), to show how a step is written here."""
    for obj in scene:
        text = task.domain.describe(obj)
        try:
            if task.domain.parse_object(text).codes == obj.codes:
                return scene[0].id, text
        except InputError:
            continue
    return scene[0].id, None
