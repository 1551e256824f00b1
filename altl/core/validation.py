"""Pydantic's validation errors in altl's words: where, what was expected, and what was found."""

from __future__ import annotations

from typing import Annotated, Any, Literal, NamedTuple, get_args, get_origin

from pydantic import Field, Strict
from pydantic_core import ErrorDetails

Loc = tuple[str | int, ...]
Kind = Literal["value", "key", "missing"]
Number = Annotated[float, Strict(), Field(allow_inf_nan=False)]  # a finite number; a whole one will do
Positive = Annotated[Number, Field(gt=0)]

_EXPECTED = {"string_type": "a string", "int_type": "a whole number", "float_type": "a number",
             "bool_type": "true or false", "list_type": "a list", "tuple_type": "a list", "dict_type": "a mapping",
             "model_type": "a mapping", "dataclass_type": "a mapping", "dataclass_args_type": "a mapping"}


class Problem(NamedTuple):
    """One thing wrong with a document.

    Attributes:
        loc: the keys and list positions leading to the offending value.
        message: what is wrong, in words, with what was found.
        kind: ``value`` (the value at ``loc`` is wrong), ``key`` (the key ending ``loc`` is unknown or
            misnamed) or ``missing`` (the required key ending ``loc`` is absent).
    """

    loc: Loc
    message: str
    kind: Kind = "value"


def shown(value: object) -> str:
    """``value`` as a user wrote it, briefly: ``'abc'``, ``2.5``, ``true``, ``a list``, ``nothing``."""
    if isinstance(value, bool):
        return str(value).lower()
    if value is None or isinstance(value, list | tuple | dict):
        return "nothing" if value is None else "a mapping" if isinstance(value, dict) else "a list"
    return repr(value if not isinstance(value, str) or len(value) <= 40 else value[:37] + "...")


def field_name(loc: Loc) -> str:
    """``("actions", 1, "label")`` → ``actions[1].label``."""
    return "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in loc).removeprefix(".")


def _keys(tp: Any, loc: Loc) -> list[str]:
    """The keys the model reached by following ``loc`` from ``tp`` admits."""
    for part in loc:
        fields = getattr(tp, "__pydantic_fields__", {})
        tp = fields[part].annotation if part in fields else (get_args(tp) or (None,))[-1]
        while get_origin(tp) is Annotated:
            tp = get_args(tp)[0]
    return list(getattr(tp, "__pydantic_fields__", {}))


def problem(error: ErrorDetails, root: type, noun: str = "key") -> Problem:
    """The ``Problem`` a pydantic error found validating ``root``; ``noun`` names an unknown key."""
    kind, loc, value, ctx = error["type"], tuple(error["loc"]), error.get("input"), error.get("ctx", {})
    got = shown(value)
    if kind == "missing" and loc and isinstance(loc[-1], int):  # a short [x, z]
        return Problem(loc[:-1], f"expected a list of two numbers [x, z], got {len(value)} items")
    if kind == "missing":
        return Problem(loc, "required key is missing", "missing")
    if kind in ("extra_forbidden", "unexpected_keyword_argument"):
        return Problem(loc, f"unknown {noun} (expected {', '.join(_keys(root, loc[:-1]))})", "key")
    if kind in _EXPECTED:
        hint = " (quote it to mean the word)" if kind == "string_type" and isinstance(value, bool) else ""
        message = f"expected {_EXPECTED[kind]}, got {got}{hint}"
    elif kind == "too_long":
        message = f"expected a list of two numbers [x, z], got {ctx['actual_length']} items"
    elif kind == "greater_than":
        message = f"must be positive, got {got}" if ctx["gt"] == 0 else f"must be more than {ctx['gt']}, got {got}"
    elif kind == "greater_than_equal":
        message = f"must be at least {ctx['ge']}, got {got}"
    elif kind == "finite_number":
        message = f"must be a finite number, got {got}"
    else:  # our own validators' ValueErrors carry the whole message
        message = str(ctx["error"]) if kind == "value_error" else error["msg"]
    if loc and loc[-1] == "[key]":  # a mapping's key failed its own check
        return Problem(loc[:-1], message, "key")
    return Problem(loc, message)
