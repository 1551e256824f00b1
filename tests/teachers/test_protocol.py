"""The teacher protocol's optional ``teacher_id``: a teacher of one's own may have it or not, and the
session file records it (through ``NoisyTeacher`` too)."""

from __future__ import annotations

import pytest

from altl.core.options import task_options
from altl.core.rngs import make_rngs
from altl.files.recording import recorded_session
from altl.files.sessionfile import read_session
from altl.sessions.loop import Session
from altl.sessions.runs import SessionConfig
from altl.sessions.wire import EventRecorder
from altl.teachers import NoisyTeacher, OracleTeacher, teacher_id_of


class OwnTeacher:
    """A teacher written from scratch (not an oracle subclass): the oracle's answers, its own kind."""

    kind = "own"

    def __init__(self, oracle: OracleTeacher, teacher_id: str | None = None) -> None:
        self.oracle = oracle
        if teacher_id is not None:
            self.teacher_id = teacher_id

    def answer(self, question):
        return self.oracle.answer(question)

    def demonstrate(self, table, index):
        return self.oracle.demonstrate(table, index)

    def confirm_contradiction(self, message):
        return self.oracle.confirm_contradiction(message)


@pytest.mark.parametrize("teacher_id", ["S01", None])
@pytest.mark.parametrize("noisy", [False, True])
def test_a_teacher_of_ones_own_is_recorded_with_its_teacher_id_or_none(sandwich, tmp_path, teacher_id, noisy):
    config = SessionConfig(sandwich, "paper", sandwich.scenes["paper"], task_options(sandwich))
    rngs = make_rngs(0)
    teacher = OwnTeacher(OracleTeacher(sandwich, config.options, rngs.teacher), teacher_id)
    if noisy:
        teacher = NoisyTeacher(teacher, 0.0, rngs.teacher)
    assert teacher_id_of(teacher) == teacher_id
    path = tmp_path / "own.mcap"
    with recorded_session(path) as emit:
        assert Session(config, teacher, rngs, EventRecorder(emit)).run().converged
    session = read_session(path).session
    assert session["teacher"] == "own" and session.get("teacher_id") == teacher_id
