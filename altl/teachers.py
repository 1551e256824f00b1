"""The teacher protocol and the teachers that need no terminal: the oracle and the replay.

A teacher answers yes/no questions and demonstrates the whole task on the table. The terminal
teacher (a person at ``altl teach``) lives in ``altl.terminal`` because it needs rich.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal, Protocol

import numpy as np

from altl.domain import SceneObject, Task
from altl.errors import AltlError, ReplayDivergence
from altl.options import Options

if TYPE_CHECKING:
    from altl.table import Placement, Table

MAX_STEP_TRIES = 40  # draws from E_i for one step before the demonstration is started again
MAX_DEMO_ATTEMPTS = 25  # whole demonstrations tried before the oracle gives up (an AltlError)


@dataclass(frozen=True)
class Question:
    """A yes/no question, with everything a teacher needs to answer it.

    Attributes:
        kind: ``label`` (can I use ``obj`` for the action?), ``feature`` (does ``attribute`` matter
            for the action?) or ``location`` (can it go where ``placement`` settled?).
        action: the action's index (execution order).
        text: the question in words, as the terminal shows it.
    """

    kind: Literal["label", "feature", "location"]
    action: int
    text: str
    obj: SceneObject | None = None
    attribute: int | None = None
    value: int | None = None
    placement: Placement | None = None
    explain: str = ""


class Teacher(Protocol):
    """What the session needs of a teacher."""

    kind: str

    def answer(self, question: Question) -> bool:
        """Yes (``True``) or no."""
        ...

    def demonstrate(self, table: Table, index: int) -> tuple[Table, list[Placement]]:
        """Show the whole task on ``table`` (empty on entry); return the table and the placements."""
        ...

    def confirm_contradiction(self, message: str) -> bool:
        """An answer contradicts earlier ones: keep it (``True``, the learner recovers) or take it back."""
        ...


class OracleTeacher:
    """Answers from the ground truth (design §4), optionally flipping yes/no answers.

    Demonstrations: the task file's demonstrations first, in order, then for each action an object
    drawn from the domain that meets the action's criteria. Each is released at a point drawn from
    E_i, kept only when it actually settles inside the accepted region (Mahalanobis ≤ r_accept).
    """

    kind = "oracle"

    def __init__(self, task: Task, options: Options, rng: np.random.Generator, noise: float = 0.0):
        self.task = task
        self.options = options
        self.rng = rng
        self.noise = noise

    def truth(self, question: Question) -> bool:
        action = self.task.actions[question.action]
        if question.kind == "label":
            return action.criteria.accepts(question.obj)
        if question.kind == "feature":
            return action.criteria.constrains(question.attribute)
        settled = question.placement.settled
        return action.expectation.mahalanobis(settled) <= self.options.accept_radius

    def answer(self, question: Question) -> bool:
        truth = self.truth(question)
        if self.noise > 0 and self.rng.random() < self.noise:
            return not truth
        return truth

    def confirm_contradiction(self, message: str) -> bool:
        return True  # a simulated teacher stands by its answer; the learner's recovery rule applies

    def demo_objects(self, index: int) -> list[tuple[SceneObject, tuple[float, float] | None]]:
        if index < len(self.task.demonstrations):
            return [(step.obj, step.at) for step in self.task.demonstrations[index]]
        domain = self.task.domain
        out = []
        for action in self.task.actions:
            fixed = action.criteria.as_mapping(domain)
            out.append((domain.random_object(self.rng, fixed=fixed), None))
        return out

    def demonstrate(self, table: Table, index: int) -> tuple[Table, list[Placement]]:
        objects = self.demo_objects(index)
        for _ in range(MAX_DEMO_ATTEMPTS):
            done = self._try_demonstration(table, objects)
            if done is not None:
                return done
        raise AltlError(
            f"the simulated teacher could not demonstrate {self.task.name!r}: in {MAX_DEMO_ATTEMPTS} attempts "
            "no stack settled with every tile inside its accepted region (check the expectations with "
            "altl validate)"
        )

    def _try_demonstration(self, table: Table, objects) -> tuple[Table, list[Placement]] | None:
        """One attempt from the empty table; ``None`` when some step cannot be placed acceptably
        on the stack built so far (the whole demonstration is then drawn again)."""
        table = table.copy()
        placements = []
        for action, (obj, at) in zip(self.task.actions, objects, strict=True):
            if at is not None:  # the task file says where: the teacher does just that
                placements.append(table.place(obj, at))
                continue
            e = action.expectation
            for _ in range(MAX_STEP_TRIES):
                point = tuple(float(v) for v in self.rng.normal(e.mean, e.std))
                trial = table.copy()
                placement = trial.place(obj, point)
                if e.mahalanobis(placement.settled) <= self.options.accept_radius:
                    table = trial
                    placements.append(placement)
                    break
            else:
                return None
        return table, placements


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


class SessionEnded(Exception):  # noqa: N818 - a signal, not an error
    """The teacher ends the session (``q``, end of input): it is saved and stops there."""


class EndOfRecord(SessionEnded):
    """The replayed record has no more answers: the session stops there (not an error)."""


class UndoRequested(Exception):  # noqa: N818 - a signal, not an error
    """The teacher takes the last answer back (``u``)."""
