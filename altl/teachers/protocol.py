"""The teacher protocol: the questions a session asks, and the signals a teacher sends back.

A teacher answers yes/no questions and demonstrates the whole task on the table. The teachers are
the oracle (``oracle.py``), the replay of a recorded session (``replay.py``) and the person at the
terminal (``altl.cli.terminal``, since it prints and reads).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal, Protocol

from altl.core.domain import SceneObject

if TYPE_CHECKING:
    from altl.world.table import Placement, Table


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



class SessionEnded(Exception):  # noqa: N818 - a signal, not an error
    """The teacher ends the session (``q``, end of input): it is saved and stops there."""


class EndOfRecord(SessionEnded):
    """The replayed record has no more answers: the session stops there (not an error)."""


class UndoRequested(Exception):  # noqa: N818 - a signal, not an error
    """The teacher takes the last answer back (``u``)."""
