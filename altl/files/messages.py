"""The messages of a session file, one type per MCAP topic.

These dataclasses are the single source of the session file's content: the recorder serialises
them to JSON and derives each channel's JSON Schema from them, the reader checks every message
against them (``parse_message``), and replay compares them.
"""

from __future__ import annotations

import math
from dataclasses import asdict, field
from typing import Annotated, Any

from pydantic import AfterValidator, Strict
from pydantic_core import PydanticCustomError

from altl.core.records import Record
from altl.files.message_values import ANSWER_KINDS, QUERY_KINDS, Name, Version, one_of, scene_ids
from altl.files.taskdata import SessionTaskSchema


class ObjectMsg(Record):
    """An object: its scene id (``None`` for one drawn from the domain), values and words."""

    id: Annotated[int, Strict()] | None  # strict in /altl/session too (read laxly for its task): 1.0 is no id
    values: dict[str, str]
    text: str


class SessionMsg(Record):
    """``/altl/session``: everything needed to rebuild the learner and re-run the session."""

    altl_version: Annotated[str, Version]
    task: Annotated[dict[str, Any], SessionTaskSchema]  # the task (domain inlined) as taskdata writes it
    scene_name: Name
    scene: Annotated[list[ObjectMsg], scene_ids]
    options: dict[str, Any]
    strategy: str
    seed: int
    trial: int
    teacher: Name
    noise: float
    demos: int
    recovery: str  # every altl version has written it
    teacher_id: Name | None = None  # who taught, in a study (``altl teach --teacher-id``)


class DemoStepMsg(Record):
    action: int
    label: str
    object: ObjectMsg
    commanded: list[float]
    settled: list[float]


class DemonstrationMsg(Record):
    """``/altl/demonstration``: one whole demonstration of the task."""

    iteration: int
    index: int
    requested: bool
    steps: list[DemoStepMsg]


class QueryMsg(Record):
    """``/altl/query``: a question the learner asks (criteria, location or demonstration)."""

    iteration: int
    kind: Annotated[str, one_of(*QUERY_KINDS)]
    action: int | None
    label: str | None
    object: ObjectMsg | None = None
    feature: str | None = None
    value: str | None = None
    point: list[float] | None = None
    deviation: float | None = None
    info_gain: float | None = None
    n_best: int | None = None
    confidence: float | None = None
    text: str = ""
    again: str | None = None  # why a question is asked a second time (a doubtful earlier answer)


def _a_time(value: float) -> float:
    if not 0 <= value < math.inf:  # NaN fails both
        raise PydanticCustomError("time", "expected a finite time of at least 0 s, got {got}", {"got": repr(value)})
    return value


Seconds = Annotated[float, AfterValidator(_a_time)]  # checked as a session file is read


class AnswerMsg(Record):
    """``/altl/answer``: the teacher's answer to the latest query of ``kind`` in ``iteration``."""

    iteration: int
    kind: Annotated[str, one_of(*ANSWER_KINDS)]
    action: int | None
    answer: bool
    teacher: str
    settled: list[float] | None = None
    repeated: bool | None = None  # given again by the loop after an undo took back a later answer
    took_back: str | None = None  # an undo: the answer it took back, in words
    seconds: Seconds | None = None  # from the question shown to the answer given; None: not timed
    reason: str | None = None  # a quit: why the teacher ended the session


class LocationStateMsg(Record):
    mean: list[float] | None
    cov: list[list[float]]
    n: int


class UpdateMsg(Record):
    """``/altl/update``: one change to an action's models."""

    iteration: int
    action: int
    cause: str
    size_before: int
    size_after: int
    hypotheses: list[dict[str, str]]
    location: LocationStateMsg
    contradiction: str | None = None
    probabilities: list[float] | None = None  # of the hypotheses listed, most probable first
    cut: bool = False  # more hypotheses are left than are listed


class IterationMsg(Record):
    """``/altl/iteration``: the state at the start of an iteration (and whether it stopped)."""

    iteration: int
    V: int
    pairing: list[int]  # the scene id paired with each action; empty while there is no pairing
    confidence: float
    stopped: bool
    task_confidence: float | None = None  # P(every action's most probable criteria are right)


class Vec3(Record):
    """A point or a size in metres: x along the table, y across it (the side view does not show it), z up."""

    x: float
    y: float
    z: float


class Quat(Record):
    """A rotation as a unit quaternion; by default no rotation."""

    x: float = 0.0
    y: float = 0.0
    z: float = 0.0
    w: float = 1.0


class Pose(Record):
    position: Vec3
    orientation: Quat


class Color(Record):
    """Red, green, blue and opacity, each from 0 to 1; opaque by default."""

    r: float
    g: float
    b: float
    a: float = 1.0


class Time(Record):
    """Seconds and nanoseconds since the epoch; 0 until the writer stamps a message with its log time."""

    sec: int = 0
    nsec: int = 0


class CubePrimitive(Record):
    pose: Pose
    size: Vec3
    color: Color


class KeyValuePair(Record):
    key: str
    value: str


class SceneEntity(Record):
    timestamp: Time
    frame_id: str
    id: str
    lifetime: Time
    frame_locked: bool
    metadata: list[KeyValuePair]
    cubes: list[CubePrimitive]
    arrows: list[dict[str, Any]] = field(default_factory=list)
    spheres: list[dict[str, Any]] = field(default_factory=list)
    cylinders: list[dict[str, Any]] = field(default_factory=list)
    lines: list[dict[str, Any]] = field(default_factory=list)
    triangles: list[dict[str, Any]] = field(default_factory=list)
    texts: list[dict[str, Any]] = field(default_factory=list)
    models: list[dict[str, Any]] = field(default_factory=list)


class SceneEntityDeletion(Record):
    timestamp: Time
    type: int
    id: str


class SceneUpdateMsg(Record):
    """``/altl/table``: the table after a placement, as ``foxglove.SceneUpdate`` (cm → m)."""

    deletions: list[SceneEntityDeletion]
    entities: list[SceneEntity]


TOPICS: dict[str, type] = {
    "/altl/session": SessionMsg,
    "/altl/demonstration": DemonstrationMsg,
    "/altl/query": QueryMsg,
    "/altl/answer": AnswerMsg,
    "/altl/update": UpdateMsg,
    "/altl/iteration": IterationMsg,
    "/altl/table": SceneUpdateMsg,
}

SCHEMA_NAMES: dict[str, str] = {
    "/altl/session": "altl.Session",
    "/altl/demonstration": "altl.Demonstration",
    "/altl/query": "altl.Query",
    "/altl/answer": "altl.Answer",
    "/altl/update": "altl.Update",
    "/altl/iteration": "altl.Iteration",
    "/altl/table": "foxglove.SceneUpdate",
}


# Open mappings whose keys are not fields: written as they are, a None value included.
_AS_IS = frozenset({"options"})


def to_json(message: Any) -> dict[str, Any]:
    """A message as plain JSON-able data, every field that is ``None`` left out (a missing field
    reads as ``None``: see ``without_none``)."""
    return without_none(asdict(message))


def without_none(data: Any) -> Any:
    """``data`` with every ``None`` left out of its mappings and lists, at any depth.

    What the session file means by a missing value: old files wrote such fields as null (and a
    pairing of an empty scene as nulls), new ones leave them out, and both read the same after
    this. ``options`` mappings are kept as they are.
    """
    if isinstance(data, dict):
        return {k: (v if k in _AS_IS else without_none(v)) for k, v in data.items() if v is not None}
    if isinstance(data, list):
        return [without_none(v) for v in data if v is not None]
    return data
