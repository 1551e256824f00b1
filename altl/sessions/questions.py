"""The questions of one execution step, in words, as the events that ask them."""

from __future__ import annotations

from functools import partial
from typing import TYPE_CHECKING

from altl.core.domain import SceneObject, Task
from altl.learning.learner import Learner
from altl.learning.strategies import Choice
from altl.sessions.events import CriteriaAsked, LocationAsked
from altl.teachers import FeatureQuestion, LabelQuestion, LocationQuestion
from altl.teachers.wording import explain_criteria, explain_location, question_text

if TYPE_CHECKING:
    from altl.world.table import Placement


def criteria_question(task: Task, learner: Learner, choice: Choice, obj: SceneObject, iteration: int,
                      confidence: float, again: str | None = None) -> CriteriaAsked:
    """The label or feature question of ``choice``, about (or placing) ``obj``.

    Args:
        confidence: the pairing's confidence at the start of the iteration, recorded with it.
        again: why the question is asked a second time, said to the teacher before it.
    """
    c = choice.candidate
    i = c.action
    text = question_text(task, c.kind, i, obj, c.attribute, c.value)
    # Worded only if the teacher asks why (the terminal's ``?``); the space it reads never changes.
    explain = partial(explain_criteria, task, learner.spaces[i], c.kind, i, obj, c.attribute)
    question: LabelQuestion | FeatureQuestion
    feature = value = None
    if c.kind == "feature" and c.attribute is not None and c.value is not None:
        feature, values = task.domain.attributes[c.attribute]
        value = values[c.value]
        question = FeatureQuestion(action=i, text=text, attribute=c.attribute, value=c.value, obj=obj,
                                   words=explain, again=again)
    else:
        question = LabelQuestion(action=i, text=text, obj=obj, words=explain, again=again)
    names_object = c.kind == "label" or c.object_id is not None
    return CriteriaAsked(iteration, question, task.actions[i].label, feature, value, names_object, c.gain,
                         choice.n_best, confidence, again)


def location_question(task: Task, action: int, obj: SceneObject, placement: Placement, point: tuple[float, float],
                      deviation: float, iteration: int) -> LocationAsked:
    """"Can it go here?" about ``obj`` placed at ``point`` (``deviation`` of the way to the edge)."""
    label = task.actions[action].label
    where = LocationQuestion(action, question_text(task, "location", action, obj, point=placement.settled), obj,
                             placement, partial(explain_location, label, obj, placement.settled, deviation,
                                     task.domain.surface_cm))
    return LocationAsked(iteration, where, label, point, deviation)
