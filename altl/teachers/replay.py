"""The replay teacher: the answers and demonstrations of a recorded session, in order."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from altl.core.domain import SceneObject
from altl.errors import ReplayDivergence
from altl.teachers.protocol import Answer, Demonstration, No, Question, Quit, TableSnapshot, Undo, reply

if TYPE_CHECKING:
    from altl.world.table import Table


@dataclass(frozen=True)
class RecordedDemo:
    """A demonstration as recorded: per action the object and the commanded point."""

    steps: tuple[tuple[SceneObject, tuple[float, float]], ...]


class ReplayTeacher:
    """The answers and demonstrations of a recorded session, in order.

    Args:
        answers: every recorded ``(kind, answer)``, in order; kind ``undo`` is a taken-back answer,
            kind ``quit`` the teacher ending the session (the last answer of a record).
        demos: every recorded demonstration, in order.
        kind: who answered in the record (``terminal``, ``oracle``…): a replay answers as they did.
        quit_reason: why the recorded teacher quit, when the record ends with a ``quit``.
    """

    def __init__(self, answers: Sequence[tuple[str, bool]], demos: Sequence[RecordedDemo],
                 kind: str = "replay", quit_reason: str = "") -> None:
        self._answers = list(answers)
        self._demos = list(demos)
        self.kind = kind
        self.quit_reason = quit_reason
        self.answered = 0
        self.demonstrated = 0
        self.ran_out = False  # the session ended because the record did, not by a recorded quit

    def _end(self, what: str) -> Quit:
        """The recorded teacher's quit when it comes next, else the end of the record."""
        if self.answered < len(self._answers) and self._answers[self.answered][0] == "quit":
            self.answered += 1
            return Quit(self.quit_reason)
        self.ran_out = True
        return Quit(f"the record ends before {what}", said=False)

    def _next(self, kind_asked: str, text: str) -> Answer:
        if self.answered >= len(self._answers) or self._answers[self.answered][0] == "quit":
            return self._end(f"answer {self.answered + 1}")
        kind, answer = self._answers[self.answered]
        if kind in ("undo", "empty-undo"):  # an undo, or one that found nothing to take back
            self.answered += 1
            return Undo()
        if kind != kind_asked:
            raise ReplayDivergence(
                f"answer {self.answered + 1}: the record answers a {kind} query, "
                f"the learner asked a {kind_asked} query ({text})"
            )
        self.answered += 1
        return reply(answer)

    def answer(self, question: Question) -> Answer:
        return self._next(question.kind, question.text)

    def confirm_contradiction(self, message: str) -> Answer:
        keep = self._next("contradiction", message)
        if isinstance(keep, No) and self.answered < len(self._answers) and self._answers[self.answered][0] == "undo":
            self.answered += 1  # the undo that taking the answer back caused, not one the teacher asked for
        return keep

    def demonstrate(self, table: Table, index: int) -> Demonstration | Quit:
        if self.demonstrated >= len(self._demos):
            return self._end(f"demonstration {self.demonstrated + 1}")
        demo = self._demos[self.demonstrated]
        self.demonstrated += 1
        placements, snapshots = [], []
        for obj, point in demo.steps:
            placements.append(table.place(obj, point))
            snapshots.append(TableSnapshot.of(table))
        return Demonstration(table, tuple(placements), tuple(snapshots))
