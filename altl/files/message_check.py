"""Reading a message back: its JSON checked against its topic's dataclass, strictly, in one line.

The writer (``messages.to_json``) leaves out every field that is ``None``; the check puts them back
before it compares the message with the dataclass.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import fields, is_dataclass
from functools import cache
from types import UnionType
from typing import Any, Union, get_args, get_origin, get_type_hints

from pydantic import TypeAdapter, ValidationError

from altl.files.messages import TOPICS


class MalformedMessage(ValueError):
    """A recorded message that does not have the shape of its topic's dataclass; the message says
    which field and why, in one line."""


class NotJson(MalformedMessage):
    """A recorded message whose bytes are not a JSON object at all."""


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
        raise NotJson(f"not valid JSON ({type(e).__name__})") from None
    if not isinstance(parsed, dict):
        raise NotJson(f"expected a JSON object, got {type(parsed).__name__}")
    if topic in TOPICS:
        try:
            # The session's task is read by the task model itself, whose validators rebuild nested
            # parts in Python (where strict mode would refuse a JSON array for a tuple).
            fill = _filler(TOPICS[topic])
            filled = json.dumps(parsed if fill is None else fill(parsed))
            _adapter(topic).validate_json(filled, strict=True if topic != "/altl/session" else None)
        except ValidationError as e:
            first = e.errors(include_url=False)[0]
            where = ".".join(str(part) for part in first["loc"]) or "the message"
            # altl's own checks say what they found already, or need not: "'red' is listed twice"
            said_got = first["type"] == "missing" or first["type"].startswith("altl_") or "got" in first["msg"]
            got = "" if said_got else f", got {_shown(first.get('input'))}"
            raise MalformedMessage(f"{where}: {first['msg']}{got}") from None
    return parsed


def _nullable(tp: Any) -> bool:
    return get_origin(tp) in (Union, UnionType) and type(None) in get_args(tp)


Fill = Callable[[Any], Any]


@cache
def _filler(tp: Any) -> Fill | None:
    """What gives a value of type ``tp`` back every field that may be ``None`` and is left out (the writer
    leaves such fields out, and the dataclasses declare some of them without a default), worked out once
    per type; ``None`` when nothing in it can be left out (a list of numbers, say), so that such values
    are not walked at all."""
    if _nullable(tp):
        rest = [a for a in get_args(tp) if a is not type(None)]
        return _filler(rest[0]) if len(rest) == 1 else None
    if get_origin(tp) is list:
        item = _filler(get_args(tp)[0])
        return None if item is None else lambda v: [item(x) for x in v] if isinstance(v, list) else v
    if not is_dataclass(tp):
        return None
    hints = get_type_hints(tp)
    parts = [(f.name, _filler(hints[f.name]), _nullable(hints[f.name])) for f in fields(tp)]
    if not any(fill is not None or nullable for _, fill, nullable in parts):
        return None

    def fill(value: Any) -> Any:
        if not isinstance(value, dict):
            return value
        out = dict(value)
        for name, part, nullable in parts:
            if name in out:
                if part is not None:
                    out[name] = part(out[name])
            elif nullable:
                out[name] = None
        return out

    return fill
