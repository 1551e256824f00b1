"""A teacher that sometimes gives the wrong yes/no answer: noise around any other teacher."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from altl.errors import InputError
from altl.teachers.protocol import Answer, Demonstration, No, Question, Quit, Teacher, Yes, flipped, teacher_id_of

if TYPE_CHECKING:
    from altl.world.table import Table


class NoisyTeacher:
    """Wraps ``teacher``: each of its yes/no answers is flipped with probability ``p``.

    One draw of ``rng.random()`` per yes/no answer, and none when ``p`` is 0, so a session with the
    oracle's own generator draws exactly what the oracle did when it flipped answers itself.
    ``Undo``/``Quit``, demonstrations and contradiction confirmations pass through unchanged.

    Args:
        teacher: the teacher whose answers are made noisy.
        p: the probability of flipping one answer, in [0, 1].
        rng: the generator the flips are drawn from (for the oracle: its own, ``rngs.teacher``).
    """

    def __init__(self, teacher: Teacher, p: float, rng: np.random.Generator) -> None:
        if not 0.0 <= p <= 1.0:
            raise InputError(f"{p} is not a probability in [0, 1]", field="noise")
        self.teacher = teacher
        self.p = p
        self.rng = rng
        self.kind = teacher.kind  # the record names who answered; the noise is in the session config
        self.teacher_id = teacher_id_of(teacher)

    def answer(self, question: Question) -> Answer:
        answer = self.teacher.answer(question)
        if isinstance(answer, (Yes, No)) and self.p > 0 and self.rng.random() < self.p:
            return flipped(answer)
        return answer

    def demonstrate(self, table: Table, index: int) -> Demonstration | Quit:
        return self.teacher.demonstrate(table, index)

    def confirm_contradiction(self, message: str) -> Answer:
        return self.teacher.confirm_contradiction(message)
