"""The events a session emits, one type per MCAP topic.

These dataclasses are the single source of the session file's content: the recorder serialises
them to JSON and derives each channel's JSON Schema from them, the reader checks every message
against them (``parse_message``), and replay compares them.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from functools import cache
from typing import Annotated, Any

from pydantic import TypeAdapter, ValidationError

from altl.files.taskdata import SessionTaskSchema


@dataclass(frozen=True)
class ObjectMsg:
    """An object: its scene id (``None`` for one drawn from the domain), values and words."""

    id: int | None
    values: dict[str, str]
    text: str


@dataclass(frozen=True)
class SessionMsg:
    """``/altl/session``: everything needed to rebuild the learner and re-run the session."""

    altl_version: str
    task: Annotated[dict[str, Any], SessionTaskSchema]  # the task (domain inlined) as taskdata writes it
    scene_name: str
    scene: list[ObjectMsg]
    options: dict[str, Any]
    strategy: str
    seed: int
    trial: int
    teacher: str
    noise: float
    demos: int
    recovery: str = "none"


@dataclass(frozen=True)
class DemoStepMsg:
    action: int
    label: str
    object: ObjectMsg
    commanded: list[float]
    settled: list[float]


@dataclass(frozen=True)
class DemonstrationMsg:
    """``/altl/demonstration``: one whole demonstration of the task."""

    iteration: int
    index: int
    requested: bool
    steps: list[DemoStepMsg]


@dataclass(frozen=True)
class QueryMsg:
    """``/altl/query``: a question the learner asks (criteria, location or demonstration)."""

    iteration: int
    kind: str  # label | feature | location | demo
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


@dataclass(frozen=True)
class AnswerMsg:
    """``/altl/answer``: the teacher's answer to the latest query of ``kind`` in ``iteration``."""

    iteration: int
    kind: str
    action: int | None
    answer: bool
    teacher: str
    settled: list[float] | None = None


@dataclass(frozen=True)
class LocationStateMsg:
    mean: list[float] | None
    cov: list[list[float]]
    n: int


@dataclass(frozen=True)
class UpdateMsg:
    """``/altl/update``: one change to an action's models."""

    iteration: int
    action: int
    cause: str
    size_before: int
    size_after: int
    hypotheses: list[dict[str, str]]
    location: LocationStateMsg
    contradiction: str | None = None


@dataclass(frozen=True)
class IterationMsg:
    """``/altl/iteration``: the state at the start of an iteration (and whether it stopped)."""

    iteration: int
    V: int
    pairing: list[int | None]
    confidence: float
    stopped: bool


@dataclass(frozen=True)
class Vec3:
    x: float
    y: float
    z: float


@dataclass(frozen=True)
class Quat:
    x: float
    y: float
    z: float
    w: float


@dataclass(frozen=True)
class Pose:
    position: Vec3
    orientation: Quat


@dataclass(frozen=True)
class Color:
    r: float
    g: float
    b: float
    a: float


@dataclass(frozen=True)
class Time:
    sec: int
    nsec: int


@dataclass(frozen=True)
class CubePrimitive:
    pose: Pose
    size: Vec3
    color: Color


@dataclass(frozen=True)
class KeyValuePair:
    key: str
    value: str


@dataclass(frozen=True)
class SceneEntity:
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


@dataclass(frozen=True)
class SceneEntityDeletion:
    timestamp: Time
    type: int
    id: str


@dataclass(frozen=True)
class SceneUpdateMsg:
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


def to_json(message: Any) -> dict[str, Any]:
    """A message as plain JSON-able data."""
    return asdict(message)


class MalformedMessage(ValueError):
    """A recorded message that does not have the shape of its topic's dataclass; the message says
    which field and why, in one line."""


@cache
def _adapter(topic: str) -> TypeAdapter[Any]:
    return TypeAdapter(TOPICS[topic])


def _shown(value: object, limit: int = 60) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 1] + "…"


def parse_message(topic: str, data: bytes) -> dict[str, Any]:
    """The JSON of a message on ``topic``, checked against the topic's dataclass.

    The check is strict, as the recorder writes: ``"yes"`` is no boolean and ``1.0`` no integer.
    Nesting deeper than the JSON parser's limit (a few hundred levels) is refused before Python's
    own parser could run out of stack. A topic altl does not know is only parsed.

    Raises:
        MalformedMessage: ``data`` is not JSON, or a field is missing or of the wrong type.
    """
    if topic in TOPICS:
        try:
            _adapter(topic).validate_json(data, strict=True)
        except ValidationError as e:
            first = e.errors(include_url=False)[0]
            if first["type"] == "json_invalid":
                raise MalformedMessage(f"not valid JSON ({first['msg'].removeprefix('Invalid JSON: ')})") from None
            where = ".".join(str(part) for part in first["loc"]) or "the message"
            got = "" if first["type"] == "missing" else f", got {_shown(first.get('input'))}"
            raise MalformedMessage(f"{where}: {first['msg']}{got}") from None
    try:
        parsed = json.loads(data)
    except (ValueError, RecursionError) as e:
        raise MalformedMessage(f"not valid JSON ({type(e).__name__})") from None
    if not isinstance(parsed, dict):
        raise MalformedMessage(f"expected a JSON object, got {type(parsed).__name__}")
    return parsed
