"""Teachers: the protocol, the oracle, the replay of a recorded session and the noise wrapper."""

from altl.teachers.noisy import NoisyTeacher
from altl.teachers.oracle import OracleTeacher
from altl.teachers.protocol import (
    Answer,
    Demonstration,
    FeatureQuestion,
    LabelQuestion,
    LocationQuestion,
    No,
    Question,
    Quit,
    Reply,
    TableSnapshot,
    Teacher,
    Undo,
    Yes,
    reply,
    teacher_id_of,
)
from altl.teachers.replay import RecordedDemo, ReplayTeacher

__all__ = [
    "Answer",
    "Demonstration",
    "FeatureQuestion",
    "LabelQuestion",
    "LocationQuestion",
    "No",
    "NoisyTeacher",
    "OracleTeacher",
    "Question",
    "Quit",
    "RecordedDemo",
    "ReplayTeacher",
    "Reply",
    "TableSnapshot",
    "Teacher",
    "Undo",
    "Yes",
    "reply",
    "teacher_id_of",
]
