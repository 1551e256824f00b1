"""Teachers: the protocol, the oracle and the replay of a recorded session."""

from altl.teachers.oracle import OracleTeacher
from altl.teachers.protocol import EndOfRecord, Question, SessionEnded, Teacher, UndoRequested
from altl.teachers.replay import RecordedDemo, ReplayTeacher

__all__ = [
    "EndOfRecord",
    "OracleTeacher",
    "Question",
    "RecordedDemo",
    "ReplayTeacher",
    "SessionEnded",
    "Teacher",
    "UndoRequested",
]
