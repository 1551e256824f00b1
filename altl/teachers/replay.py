"""The replay teacher: the answers and demonstrations of a recorded session, in order."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from altl.core.domain import SceneObject
from altl.errors import ReplayDivergence
from altl.teachers.protocol import EndOfRecord, Question, UndoRequested

if TYPE_CHECKING:
    from altl.world.table import Placement, Table


@dataclass(frozen=True)
class RecordedDemo:
    """A demonstration as recorded: per action the object and the commanded point."""

    steps: tuple[tuple[SceneObject, tuple[float, float]], ...]


class ReplayTeacher:
    """The answers and demonstrations of a recorded session, in order (design §4)."""

    kind = "replay"

    def __init__(self, answers: Sequence[tuple[str, bool]], demos: Sequence[RecordedDemo]):
        self._answers = list(answers)
        self._demos = list(demos)
        self.answered = 0
        self.demonstrated = 0

    @property
    def exhausted(self) -> bool:
        return self.answered >= len(self._answers)

    def _next(self, kind_asked: str, text: str) -> bool:
        if self.answered >= len(self._answers):
            raise EndOfRecord(f"the record ends before answer {self.answered + 1}")
        kind, answer = self._answers[self.answered]
        if kind == "undo":
            self.answered += 1
            raise UndoRequested("recorded undo")
        if kind != kind_asked:
            raise ReplayDivergence(
                f"answer {self.answered + 1}: the record answers a {kind} query, "
                f"the learner asked a {kind_asked} query ({text})"
            )
        self.answered += 1
        return answer

    def answer(self, question: Question) -> bool:
        return self._next(question.kind, question.text)

    def confirm_contradiction(self, message: str) -> bool:
        keep = self._next("contradiction", message)
        if not keep and self.answered < len(self._answers) and self._answers[self.answered][0] == "undo":
            self.answered += 1  # the undo that taking the answer back caused, not one the teacher asked for
        return keep

    def demonstrate(self, table: Table, index: int) -> tuple[Table, list[Placement]]:
        if self.demonstrated >= len(self._demos):
            raise EndOfRecord(f"the record ends before demonstration {self.demonstrated + 1}")
        demo = self._demos[self.demonstrated]
        self.demonstrated += 1
        return table, [table.place(obj, point) for obj, point in demo.steps]


