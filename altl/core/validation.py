"""Pydantic's validation errors in altl's words: where, what was expected, and what was found."""

from __future__ import annotations

from typing import Annotated, Any, Literal, NamedTuple, get_args, get_origin

from pydantic import AfterValidator, Field, Strict
from pydantic_core import ErrorDetails

Loc = tuple[str | int, ...]
Kind = Literal["value", "key", "missing"]
Number = Annotated[float, Strict(), Field(allow_inf_nan=False)]  # a finite number; a whole one will do
Positive = Annotated[Number, Field(gt=0)]
Count = Annotated[int, Strict(), Field(ge=0, le=10_000)]  # the bound keeps a 400-digit number out of the loops
SHOWN = 80  # the most characters of a value that a message quotes
_TWO = "expected a list of two numbers [x, z], got {actual_length} items"
_WORDS = {"missing": "required key is missing", "extra_forbidden": "unknown {noun} (expected {keys})",
          "positive": "must be positive, got {got}", "greater_than_equal": "must be at least {ge}, got {got}",
          "less_than_equal": "must be at most {le}, got {got}", "finite_number": "must be a finite number, got {got}",
          "greater_than": "must be more than {gt}, got {got}", "too_long": _TWO, "too_short": _TWO,
          "literal_error": "expected {expected}, got {got}",
          **{f"{t}_type": f"expected {what}, got {{got}}" for t, what in [
              ("string", "a string"), ("int", "a whole number"), ("float", "a number"), ("bool", "true or false"),
              ("list", "a list"), ("tuple", "a list"), ("dict", "a mapping"), ("model", "a mapping"),
              ("dataclass", "a mapping"), ("dataclass_args", "a mapping")]}}


class Problem(NamedTuple):
    """One thing wrong with a document: the keys and list positions ``loc`` leading to it, what is wrong,
    and its ``kind``: the ``value`` at ``loc`` is wrong, the ``key`` ending ``loc`` is unknown, or the
    required key ending ``loc`` is ``missing``."""

    loc: Loc
    message: str
    kind: Kind = "value"


def brief(text: str) -> str:
    """``text`` cut to ``SHOWN`` characters, with "…" where it was cut."""
    return text if len(text) <= SHOWN else text[: SHOWN - 1] + "…"


def shown(value: object) -> str:
    """``value`` as a user wrote it, briefly: ``'abc'``, ``2.5``, ``true``, ``a list``, ``nothing``."""
    if isinstance(value, bool) or value is None:
        return "nothing" if value is None else str(value).lower()
    if isinstance(value, list | tuple | dict):
        return "a mapping" if isinstance(value, dict) else "a list"
    return brief(repr(value))


def within(low: float, high: float, above: bool = False, below: bool = False) -> AfterValidator:
    """A check that a number is from ``low`` to ``high``, excluding ``low`` when ``above``, ``high`` when ``below``."""
    def check(x: float) -> float:
        if (x > low if above else x >= low) and (x < high if below else x <= high):
            return x
        bounds = (f"{'above' if above else 'at least'} {low:g} and {'below' if below else 'at most'} {high:g}"
                  if above or below else f"between {low:g} and {high:g}")
        raise ValueError(f"must be {bounds}, got {shown(x)}")
    return AfterValidator(check)


def field_name(loc: Loc) -> str:
    """``("actions", 1, "label")`` → ``actions[1].label``."""
    return "".join(f"[{p}]" if isinstance(p, int) else f".{brief(p)}" for p in loc).removeprefix(".")


def _keys(tp: Any, loc: Loc) -> str:
    """The keys admitted by the model reached by following ``loc`` from ``tp``."""
    for part in loc:
        fields = getattr(tp, "__pydantic_fields__", {})
        tp = fields[part].annotation if part in fields else (get_args(tp) or (None,))[-1]
        while get_origin(tp) is Annotated:
            tp = get_args(tp)[0]
    return ", ".join(getattr(tp, "__pydantic_fields__", {}))


def problem(error: ErrorDetails, root: type, noun: str = "key") -> Problem:
    """The ``Problem`` a pydantic error found validating ``root``; ``noun`` names an unknown key."""
    kind, loc, value, ctx = error["type"], tuple(error["loc"]), error.get("input"), error.get("ctx", {})
    if kind == "missing" and loc and isinstance(loc[-1], int):  # a short [x, z]
        return Problem(loc[:-1], _TWO.format(actual_length=len(value)))
    kind = {"unexpected_keyword_argument": "extra_forbidden"}.get(kind, "positive" if ctx.get("gt") == 0 else kind)
    keys = _keys(root, loc[:-1]) if kind == "extra_forbidden" else ""
    message = (str(ctx["error"]) if kind == "value_error"  # our own validators' ValueErrors say it all
               else _WORDS[kind].format(**ctx, got=shown(value), noun=noun, keys=keys) if kind in _WORDS
               else error["msg"])
    if kind == "string_type" and isinstance(value, bool):
        message += " (quote it to mean the word)"
    if loc and loc[-1] == "[key]":  # a mapping's key failed its own check
        return Problem(loc[:-1], message, "key")
    return Problem(loc, message, "missing" if kind == "missing" else "key" if kind == "extra_forbidden" else "value")
