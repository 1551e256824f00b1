"""The robot's questions in plain words, and what it says when asked to explain one."""

from __future__ import annotations

from altl.core.domain import SceneObject, Task
from altl.learning.version_space import VersionSpace


def question_text(task: Task, kind: str, action: int, obj: SceneObject | None = None, attribute: int | None = None,
                  value: int | None = None, point: tuple[float, float] | None = None) -> str:
    """The question in plain words, as the terminal asks it (what each kind needs: label and
    location an object, feature an attribute and value, location the settled point)."""
    label = task.actions[action].label
    if kind == "feature" and attribute is not None and value is not None:
        name, values = task.domain.attributes[attribute]
        return f"Does the {name} ({values[value]}) matter for {label}?"
    if obj is None:
        raise ValueError(f"a {kind} question names an object")
    if kind == "label":
        return f"Can I use object {obj.id} ({task.domain.describe(obj)}) for {label}?"
    x, z = point if point is not None else (float("nan"), float("nan"))
    return f"Can object {obj.id} ({task.domain.describe(obj)}) go here for {label}? x = {_cm(x)}, z = {_cm(z)}"


def _cm(value: float) -> str:
    """``value`` in cm to a millimetre; what rounds to zero is ``0.0 cm``, never ``-0.0 cm``."""
    return f"{round(value, 1) + 0.0:.1f} cm"


def explain_criteria(task: Task, space: VersionSpace, kind: str, action: int, obj: SceneObject,
                     attribute: int | None) -> str:
    """Why the robot asks: what its committee of hypotheses for the action says."""
    label = task.actions[action].label
    hyps = "; ".join(h.describe(task.domain) for h in space.hypotheses(limit=8))
    more = "" if space.size <= 8 else f" (and {space.size - 8} more)"
    head = f"For {label} the robot still has {space.size} hypotheses: {hyps}{more}. "
    if kind == "label":
        yes = int(space.positive_votes([obj])[0])
        verb = _agree(yes, "accepts", "accept")
        return head + (f"{yes} of them {verb} object {obj.id} ({task.domain.describe(obj)}). "
                       f"Say y if it can be used for {label}, n if not.")
    if attribute is None:
        raise ValueError("a feature question names an attribute")
    name = task.domain.attributes[attribute][0]
    j = int(space.feature_counts()[attribute])
    verb = _agree(j, "requires", "require")
    return head + (f"{j} of them {verb} a particular {name}. Say y if the {name} matters for {label} "
                   f"(only objects with this {name} will do), n if any {name} will do.")


def _agree(n: int, one: str, many: str) -> str:
    """The verb agreeing with "``n`` of them": singular for exactly one."""
    return one if n == 1 else many


def explain_location(label: str, obj: SceneObject, settled: tuple[float, float], deviation: float,
                     surface: float | None = None) -> str:
    """What "Can it go here?" asks about (``surface``: the table top's z, to read z against)."""
    table = f"; the table top is at z = {_cm(surface)}" if surface is not None else ""
    return (f"The robot placed object {obj.id} where it settled at x = {_cm(settled[0])}, "
            f"z = {_cm(settled[1])} (x = 0 is the assembly spot{table}). It aimed {deviation:.0%} of the way "
            f"from where it expects {label} to the edge of the places it would consider. Say y if {label} may "
            "end up there, n if not.")


def demonstration_reason(confidence: float, threshold: float) -> str:
    """Why the robot asks for the whole task again, in its own words (``confidence``: of its best
    pairing of actions with objects; ``threshold``: the ``confidence_threshold`` it needs)."""
    if confidence < threshold:
        return (f"I am not sure which object goes with which action: the best pairing I can make is only "
                f"{confidence:.0%} likely, and I need {threshold:.0%} (confidence_threshold).")
    return "I would like to see the whole task again before I go on."
