"""Asking a question again: which earlier answer it repeats, and the one line that says why.

A learner that assumes its teacher may err keeps asking the most informative question, and that can
be one already answered, when the answer went against what the learner believed. The teacher then
hears the question after one line saying why it comes again. A label question is the same question
when it names an object with the same values as the earlier one, whatever its id: to the learner the
two objects are one (the line then names the object asked about before).
"""

from __future__ import annotations

from dataclasses import dataclass

from altl.core.domain import SceneObject
from altl.learning.learner import Learner
from altl.learning.strategies import Choice

# An answer went against what the learner believed when it had held the other answer at least twice
# as likely. The most informative questions are close calls, so an answer that had, say, a 47 %
# chance is only one side of a coin the learner could not call: it is not said to go against anything.
AGAINST_BELIEF = 1 / 3


Key = tuple[str, int, int | tuple[int, ...]]


@dataclass(frozen=True)
class Asked:
    """One criteria question answered: ``key`` names it, ``yes_before`` is P(yes) before the answer,
    ``object_id`` the object a label question named."""

    key: Key
    answer: bool
    yes_before: float
    object_id: int | None = None


def asked_key(choice: Choice, obj: SceneObject) -> Key:
    """What makes two questions the same: kind, action, and the object's values (label) or the
    attribute (feature)."""
    c = choice.candidate
    if c.kind == "feature" and c.attribute is not None:
        return ("feature", c.action, c.attribute)
    return ("label", c.action, obj.codes)


def yes_probability(learner: Learner, choice: Choice, obj: SceneObject) -> float:
    """How probable the learner holds a "yes" to the question, before it is answered."""
    c = choice.candidate
    space = learner.spaces[c.action]
    if c.kind == "feature" and c.attribute is not None:
        return float(space.feature_shares()[c.attribute])
    return float(space.vote_probabilities([obj])[0])


def remember(asked: tuple[Asked, ...], key: Key, answer: bool, yes_before: float,
             object_id: int | None = None) -> tuple[Asked, ...]:
    return (*asked, Asked(key, answer, yes_before, object_id))


def again_reason(asked: tuple[Asked, ...], key: Key, object_id: int | None = None) -> str | None:
    """The line said before a question asked before, or ``None`` the first time (``object_id``: the
    object a label question names now)."""
    earlier = [a for a in asked if a.key == key]
    if not earlier:
        return None
    last = earlier[-1]
    said = "yes" if last.answer else "no"
    believed = last.yes_before if last.answer else 1.0 - last.yes_before
    about = (f", about an object like object {last.object_id}"
             if last.object_id is not None and last.object_id != object_id else "")
    if believed < AGAINST_BELIEF:
        return (f"I am asking this again{about}: your earlier '{said}' went against what I had learned "
                f"(I thought '{said}' had a {believed:.0%} chance), so I want to be sure.")
    return f"I am asking this again{about}: I am not yet sure enough (you said '{said}' before)."
