"""The teacher protocol: the questions a session asks, and the answers a teacher gives back.

A teacher answers yes/no questions and demonstrates the whole task on the table. Every reply is a
value: ``Yes``/``No``, ``Undo`` (take the last answer back) or ``Quit`` (end the session). The
teachers are the oracle (``oracle.py``), the replay of a recorded session (``replay.py``), the noise
wrapper around either (``noisy.py``) and the person at the terminal (``altl.cli.terminal``, since it
prints and reads).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, ClassVar, Protocol

from altl.core.domain import SceneObject
from altl.core.text import is_name
from altl.errors import InputError

if TYPE_CHECKING:
    from altl.core.tiles import TileState
    from altl.world.table import Placement, Table


# -- questions -------------------------------------------------------------------------------------
@dataclass(frozen=True, kw_only=True)
class CriteriaQuestion:
    """What a label and a feature question share (given by keyword).

    Attributes:
        action: the action's index (execution order).
        text: the question in words, as the terminal shows it.
        obj: the object asked about (label), or the one the robot then places (feature).
        words: what gives ``explain``, the words of why the robot asks (the terminal's ``?``), when they
            are read: a simulated teacher never reads them, so a simulated session never words them.
        again: when the robot asks this a second time, why (said before the question).
    """

    action: int
    text: str
    obj: SceneObject
    words: Callable[[], str] = field(default=str, compare=False, repr=False)  # worded from the fields above
    again: str | None = None

    @property
    def explain(self) -> str:
        """Why the robot asks, in words (the terminal's ``?``)."""
        return self.words()


@dataclass(frozen=True, kw_only=True)
class LabelQuestion(CriteriaQuestion):
    """Can ``obj`` be used for the action?"""

    kind: ClassVar[str] = "label"


@dataclass(frozen=True, kw_only=True)
class FeatureQuestion(CriteriaQuestion):
    """Does the attribute matter for the action (only objects with value ``value`` will do)?

    Attributes:
        attribute: the attribute's index in the domain.
        value: the value index the question names (the one the action's examples share).
    """

    kind: ClassVar[str] = "feature"
    attribute: int
    value: int


@dataclass(frozen=True)
class LocationQuestion:
    """Can the object stay where ``placement`` settled?

    Attributes:
        action: the action's index (execution order).
        text: the question in words.
        obj: the object placed.
        placement: where the robot placed it and where it settled.
        words: what gives ``explain``, the words of what the question is about, when they are read.
    """

    kind: ClassVar[str] = "location"
    action: int
    text: str
    obj: SceneObject
    placement: Placement
    words: Callable[[], str] = field(default=str, compare=False, repr=False)  # worded from the fields above

    @property
    def explain(self) -> str:
        """What the question is about, in words (the terminal's ``?``)."""
        return self.words()


Question = LabelQuestion | FeatureQuestion | LocationQuestion


# -- answers ---------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Yes:
    """Yes (to a contradiction: keep the answer).

    Attributes:
        seconds: how long the person took, from the question shown to the answer given; ``None``
            for a simulated teacher. Not part of the answer's equality: the same answer given
            faster is the same answer (a replay gives it back without the person's clock).
    """

    value: ClassVar[bool] = True
    seconds: float | None = field(default=None, compare=False)


@dataclass(frozen=True)
class No:
    """No (to a contradiction: take the answer back).

    Attributes:
        seconds: how long the person took to answer (see ``Yes``); ``None`` for a simulated teacher.
    """

    value: ClassVar[bool] = False
    seconds: float | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Undo:
    """Take the last answer back and ask again."""


@dataclass(frozen=True)
class Quit:
    """End the session here (it is saved). ``reason`` says why, e.g. ``quit`` or ``end of input``.

    ``said``: the teacher ended it, and the session file records that as an answer; a replay whose
    record runs out ends without having been told to (``said=False``), so nothing is recorded.
    """

    reason: str = ""
    said: bool = True


Reply = Yes | No
Answer = Yes | No | Undo | Quit


def reply(value: bool, seconds: float | None = None) -> Reply:
    """``Yes()`` for ``True``, ``No()`` for ``False``, with the response time ``seconds`` if measured."""
    return Yes(seconds) if value else No(seconds)


def flipped(answer: Answer) -> Answer:
    """The opposite of a yes/no answer (given as fast); ``Undo`` and ``Quit`` are left as they are."""
    if isinstance(answer, (Yes, No)):
        return reply(not answer.value, answer.seconds)
    return answer


# -- demonstrations --------------------------------------------------------------------------------
@dataclass(frozen=True)
class TableSnapshot:
    """The table as it was at one moment: the placed tiles' poses and the parked objects.

    Attributes:
        placed: every placed tile, in placement order.
        parked: the scene objects waiting beside the assembly spot, as ``(object, x, z)`` in cm.
    """

    placed: tuple[TileState, ...]
    parked: tuple[tuple[SceneObject, float, float], ...]

    @classmethod
    def of(cls, table: Table) -> TableSnapshot:
        return cls(tuple(table.tiles()), tuple(table.parked))

    def tiles(self) -> Sequence[TileState]:
        return self.placed


@dataclass(frozen=True)
class Demonstration:
    """A whole demonstration: the table it ended on, each step's placement and the table after it.

    Attributes:
        table: the table with the demonstrated stack on it.
        placements: one per action, in execution order.
        snapshots: the table right after each placement (same length as ``placements``).
    """

    table: Table
    placements: tuple[Placement, ...]
    snapshots: tuple[TableSnapshot, ...]


class Teacher(Protocol):
    """What the session needs of a teacher.

    Attributes:
        kind: the teacher as the session file records it (``oracle``, ``terminal``, a plug-in's name).

    A teacher may also have ``teacher_id``, who it stands for in a study (``altl teach --teacher-id``):
    a non-empty string, recorded in the session file, or ``None``. It is optional, so it is not part of
    the protocol's type: ``teacher_id_of`` reads it, ``None`` for a teacher without one.
    """

    kind: str

    def answer(self, question: Question) -> Answer:
        """``Yes``/``No``, or ``Undo``/``Quit``."""
        ...

    def demonstrate(self, table: Table, index: int) -> Demonstration | Quit:
        """Show the whole task on ``table`` (empty on entry), or end the session."""
        ...

    def confirm_contradiction(self, message: str) -> Answer:
        """An answer contradicts earlier ones: keep it (``Yes``, the learner recovers), take it back
        (``No``) or end the session (``Quit``)."""
        ...


ANSWERS = "Yes/No/Undo/Quit"


def reply_problem(answer: object) -> str | None:
    """What is wrong with ``answer`` as a teacher's reply (the end of a sentence), or ``None``."""
    if isinstance(answer, (Yes, No)):
        if isinstance(answer, Yes) == isinstance(answer, No) or answer.value is not isinstance(answer, Yes):
            return ": a Yes's value is True and a No's False"
        s = answer.seconds
        if s is not None and (isinstance(s, bool) or not isinstance(s, (int, float)) or not math.isfinite(s) or s < 0):
            return ": seconds must be None or a finite time of at least 0"
        return None
    if isinstance(answer, Quit):
        if not isinstance(answer.reason, str) or not isinstance(answer.said, bool):
            return ": a Quit's reason is a string and said is True or False"
        return None
    return None if isinstance(answer, Undo) else f", not {ANSWERS}"


def kind_of(teacher: Teacher) -> str:
    """``teacher``'s ``kind``; ``InputError`` if it is not a non-empty string of one line (the session
    file records it, and a file that cannot say who taught is not read back)."""
    kind = getattr(teacher, "kind", None)
    if not is_name(kind):
        raise InputError(f"a teacher's kind is a non-empty string without control characters, got {kind!r:.80}")
    return kind


def teacher_id_of(teacher: Teacher) -> str | None:
    """``teacher``'s optional ``teacher_id`` (see ``Teacher``), ``None`` if it has none; ``InputError``
    if it is not a non-empty string of one line."""
    found = getattr(teacher, "teacher_id", None)
    if found is not None and not is_name(found):
        raise InputError(f"a teacher's teacher_id is None or a non-empty string without control characters, got "
                         f"{found!r:.80}")
    return found
