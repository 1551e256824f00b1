"""Pydantic's validation errors in altl's words: where, what was expected, and what was found."""

from __future__ import annotations

from collections.abc import Iterable
from typing import Annotated, NamedTuple

from pydantic import Field, Strict, ValidationError, ValidatorFunctionWrapHandler, WrapValidator
from pydantic_core import ErrorDetails, InitErrorDetails, PydanticCustomError

Loc = tuple[str | int, ...]
Number = Annotated[float, Strict(), Field(allow_inf_nan=False)]  # a finite number; a whole one will do
Positive = Annotated[Number, Field(gt=0)]
Count = Annotated[int, Strict(), Field(ge=0, le=10_000)]  # the bound keeps a 400-digit number out of the loops
SHOWN = 80  # the most characters of a value that a message quotes
_TWO = "expected a list of two numbers [x, z], got {actual_length} items"
_WORDS = {"missing": "required key is missing", "value_error": "{error}", "too_long": _TWO,
          "positive": "must be positive, got {got}", "greater_than_equal": "must be at least {ge}, got {got}",
          "less_than_equal": "must be at most {le}, got {got}", "finite_number": "must be a finite number, got {got}",
          "greater_than": "must be more than {gt}, got {got}", "literal_error": "expected {expected}, got {got}",
          **{f"{t}_type": f"expected {what}, got {{got}}" for t, what in [
              ("string", "a string"), ("int", "a whole number"), ("float", "a number"), ("bool", "true or false"),
              ("list", "a list"), ("tuple", "a list"), ("dict", "a mapping"), ("model", "a mapping"),
              ("dataclass", "a mapping"), ("dataclass_args", "a mapping")]}}


class Problem(NamedTuple):
    """``message`` about the value at ``loc`` (keys and list positions), or about its last key when ``key``."""

    loc: Loc
    message: str
    key: bool = False


def brief(text: str, limit: int = SHOWN) -> str:
    """``text`` cut to ``limit`` characters, with "…" where it was cut."""
    return text if len(text) <= limit else text[: limit - 1] + "…"


def shown(value: object) -> str:
    """``value`` as a user wrote it, briefly: ``'abc'``, ``2.5``, ``true``, ``a list``, ``nothing``."""
    if isinstance(value, bool) or value is None:
        return "nothing" if value is None else str(value).lower()
    if isinstance(value, list | tuple | dict):
        return "a mapping" if isinstance(value, dict) else "a list"
    written = getattr(value, "text", None)  # a number read from YAML keeps how it was written: 1e3, not 1000.0
    return brief(written if isinstance(value, int | float) and isinstance(written, str) and written else repr(value))


def within(low: float, high: float, above: bool = False, below: bool = False) -> WrapValidator:
    """A check that a number is from ``low`` to ``high``, excluding ``low`` when ``above``, ``high`` when
    ``below``; a value out of range is quoted as it was written (``1e3``, ``2``)."""
    def check(value: object, number: ValidatorFunctionWrapHandler) -> float:
        x = number(value)
        if (x > low if above else x >= low) and (x < high if below else x <= high):
            return float(x)
        bounds = (f"{'above' if above else 'at least'} {low:g} and {'below' if below else 'at most'} {high:g}"
                  if above or below else f"between {low:g} and {high:g}")
        raise ValueError(f"must be {bounds}, got {shown(value)}")
    return WrapValidator(check)


def field_name(loc: Loc) -> str:
    """``("actions", 1, "label")`` → ``actions[1].label``."""
    return "".join(f"[{p}]" if isinstance(p, int) else f".{brief(p)}" for p in loc).removeprefix(".")


def fail(loc: Loc, message: str, key: bool = False) -> ValidationError:
    """A ``Problem`` as pydantic's error; raised in a validator, pydantic puts the value's loc before ``loc``."""
    error = PydanticCustomError("altl_key" if key else "altl_value", message)
    return ValidationError.from_exception_data("altl", [InitErrorDetails(type=error, loc=loc, input=None)])


def known(fields: Iterable[str], data: object, noun: str = "key") -> object:
    """``data``, after checking that a mapping has no key but ``fields`` (``noun`` names an unknown one)."""
    for key in data if isinstance(data, dict) else ():
        if key not in fields:
            raise fail((key,), f"unknown {noun} (expected {', '.join(fields)})", key=True)
    return data


def problem(error: ErrorDetails) -> Problem:
    """The ``Problem`` one pydantic error states."""
    kind, loc, value, ctx = error["type"], tuple(error["loc"]), error.get("input"), error.get("ctx", {})
    if kind.startswith("altl_"):
        return Problem(loc, error["msg"], kind == "altl_key")
    if kind == "missing" and loc and isinstance(loc[-1], int):  # a short [x, z]
        return Problem(loc[:-1], _TWO.format(actual_length=len(value)))
    kind = "positive" if ctx.get("gt") == 0 else kind
    message = _WORDS[kind].format(**ctx, got=shown(value)) if kind in _WORDS else error["msg"]
    if kind == "string_type" and isinstance(value, bool):
        message += " (quote it to mean the word)"
    key = bool(loc) and loc[-1] == "[key]"  # a mapping's key failed its own check
    return Problem(loc[:-1] if key else loc, message, key)
