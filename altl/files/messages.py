"""The messages of a session file, one type per MCAP topic.

These dataclasses are the single source of the session file's content: the recorder serialises
them to JSON and derives each channel's JSON Schema from them, the reader checks every message
against them (``parse_message``), and replay compares them.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field, fields, is_dataclass
from functools import cache
from types import UnionType
from typing import Annotated, Any, Union, get_args, get_origin, get_type_hints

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
    teacher_id: str | None = None  # who taught, in a study (``altl teach --teacher-id``)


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
    again: str | None = None  # why a question is asked a second time (a doubtful earlier answer)


@dataclass(frozen=True)
class AnswerMsg:
    """``/altl/answer``: the teacher's answer to the latest query of ``kind`` in ``iteration``."""

    iteration: int
    kind: str
    action: int | None
    answer: bool
    teacher: str
    settled: list[float] | None = None
    repeated: bool | None = None  # given again by the loop after an undo took back a later answer
    took_back: str | None = None  # an undo: the answer it took back, in words
    seconds: float | None = None  # from the question shown to the answer given; None: not timed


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
    probabilities: list[float] | None = None  # of the hypotheses listed, most probable first
    cut: bool = False  # more hypotheses are left than are listed


@dataclass(frozen=True)
class IterationMsg:
    """``/altl/iteration``: the state at the start of an iteration (and whether it stopped)."""

    iteration: int
    V: int
    pairing: list[int]  # the scene id paired with each action; empty while there is no pairing
    confidence: float
    stopped: bool
    task_confidence: float | None = None  # P(every action's most probable criteria are right)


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
    try:
        parsed = json.loads(data)
    except (ValueError, RecursionError) as e:
        raise MalformedMessage(f"not valid JSON ({type(e).__name__})") from None
    if not isinstance(parsed, dict):
        raise MalformedMessage(f"expected a JSON object, got {type(parsed).__name__}")
    if topic in TOPICS:
        try:
            # The session's task is read by the task model itself, whose validators rebuild nested
            # parts in Python (where strict mode would refuse a JSON array for a tuple).
            filled = json.dumps(_filled(TOPICS[topic], parsed))
            _adapter(topic).validate_json(filled, strict=topic != "/altl/session")
        except ValidationError as e:
            first = e.errors(include_url=False)[0]
            where = ".".join(str(part) for part in first["loc"]) or "the message"
            got = "" if first["type"] == "missing" else f", got {_shown(first.get('input'))}"
            raise MalformedMessage(f"{where}: {first['msg']}{got}") from None
    return parsed


def _nullable(tp: Any) -> bool:
    return get_origin(tp) in (Union, UnionType) and type(None) in get_args(tp)


def _filled(tp: Any, value: Any) -> Any:
    """``value`` with every field of ``tp`` that may be ``None`` and is left out set to ``None``: the
    writer leaves such fields out, and the dataclasses declare some of them without a default."""
    if _nullable(tp):
        rest = [a for a in get_args(tp) if a is not type(None)]
        return _filled(rest[0], value) if len(rest) == 1 else value
    if get_origin(tp) is list and isinstance(value, list):
        return [_filled(get_args(tp)[0], v) for v in value]
    if is_dataclass(tp) and isinstance(value, dict):
        hints = get_type_hints(tp)
        out = dict(value)
        for f in fields(tp):
            if f.name in out:
                out[f.name] = _filled(hints[f.name], out[f.name])
            elif _nullable(hints[f.name]):
                out[f.name] = None
        return out
    return value
