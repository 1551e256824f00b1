"""What an undo takes back: the session loop's state as one frozen value, and which one to go back to."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from altl.core.records import Record
from altl.learning.learner import Learner
from altl.sessions.asked_again import Asked
from altl.sessions.trace import Trace


class Given(Record):
    """One answer of an iteration: its kind, the yes/no, and the question in words."""

    kind: str
    answer: bool
    question: str


class LoopState(Record):
    """Everything the loop knows that an undo takes back.

    Attributes:
        learner: the task model learned so far.
        trace: Table II and the counters, folded from the events.
        iteration: the current iteration (0 during the first demonstrations).
        demos_given: demonstrations the teacher has given.
        demo_queries: demonstrations the learner has asked for.
        checks: checking demonstrations asked for by the recovery policy.
        contradictions_at_demo: contradictions found before the latest demonstration query.
        answers: answers (and contradiction confirmations) given in the current iteration.
        rng: the learner generator's state when this state was saved for an undo.
        asked: every criteria question answered so far, with the answer and how probable a "yes"
            was before it (to say why a question is asked again).
        located: (action, x, z) of every settled point a location question was asked about.
        given: the answers given in the current iteration, in order (what an undo gives again).
    """

    learner: Learner
    trace: Trace = Trace()
    iteration: int = 0
    demos_given: int = 0
    demo_queries: int = 0
    checks: int = 0
    contradictions_at_demo: int = 0
    answers: int = 0
    rng: Mapping[str, Any] | None = None
    asked: tuple[Asked, ...] = ()
    located: tuple[tuple[int, float, float], ...] = ()
    given: tuple[Given, ...] = ()


# What taking back a contradicting demonstration takes back, in words.
DEMONSTRATION_TAKEN_BACK = "the demonstration that conflicted with what was shown before; it is asked again"


def taken_back(given: tuple[Given, ...], drop: int) -> str | None:
    """What an undo takes back, in words (``drop``: how many of the iteration's last answers go)."""
    if not given:
        return None
    last = given[-drop] if len(given) >= drop else given[0]
    if last.kind == "contradiction":  # the evidence taken back was a demonstration
        return DEMONSTRATION_TAKEN_BACK
    return f"{'yes' if last.answer else 'no'!r} to {last.question}"


def undo_target(saved: list[LoopState], current: LoopState) -> tuple[LoopState, tuple[Given, ...]]:
    """The state to go back to for an undo, taken off ``saved`` (the state at the end of each
    iteration so far, the latest last; never empty while an iteration runs), and the answers of that
    iteration up to the last one.

    That is the start of the iteration holding the last answer: the current one, or the one before
    when nothing was answered in this one yet. Going back to its start and giving its earlier answers
    again takes back exactly the last answer.
    """
    target = saved.pop()
    if current.answers == 0 and saved and target.answers > 0:
        return saved.pop(), target.given
    return target, current.given
