"""The values a session message's fields may take beyond their types, checked as a file is read: what no
altl writes (a name with an escape in it, a version that names no release, a kind of query or answer it
does not know, scene ids JSON readers cannot hold or one used twice) is a malformed message, refused
naming the field, not a replay that goes astray later."""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import AfterValidator
from pydantic_core import PydanticCustomError

from altl.core.limits import MAX_SCENE_ID
from altl.core.text import is_name, one_line
from altl.core.version import names_release

QUERY_KINDS = ("label", "feature", "location", "demo")
# What an answer answers: a query of its kind, or it is the teacher's undo, contradiction decision or quit.
ANSWER_KINDS = (*QUERY_KINDS, "undo", "empty-undo", "contradiction", "quit")


def _refuse(what: str, value: object) -> PydanticCustomError:
    """A recorded value that no altl writes: ``what`` it must be, and the value, in one line."""
    return PydanticCustomError("altl_value", "{what}, got {got}", {"what": what, "got": one_line(repr(value), 60)})


def _a_name(value: str) -> str:
    if not is_name(value):  # the rule of --teacher-id and a task file's names: replay shows it, export writes it
        raise _refuse("must not be empty or hold a control character (a newline, a tab, an escape)", value)
    return value


def _a_version(value: str) -> str:
    if not names_release(value):
        raise _refuse("expected the version of the altl that wrote the file, like 0.1.0", value)
    return value


def one_of(*kinds: str) -> AfterValidator:
    """A check that a string is one of ``kinds``."""
    def check(value: str) -> str:
        if value not in kinds:
            raise _refuse(f"expected one of {', '.join(kinds)}", value)
        return value
    return AfterValidator(check)


def _scene_ids(scene: list[Any]) -> list[Any]:
    """A scene's ids as a task file's scenes must have them: whole numbers from 1 to 2^53 - 1, each once."""
    seen: dict[int, int] = {}
    for k, o in enumerate(scene):
        if o.id is None:  # not one of a scene's objects: nothing to pair it by
            continue
        if not 0 < o.id <= MAX_SCENE_ID:
            raise PydanticCustomError("altl_value", "object {k}: its id must be from 1 to 2^53 - 1 ({top}, the "
                                      "largest whole number JSON readers hold exactly), got {got}",
                                      {"k": k, "top": MAX_SCENE_ID, "got": o.id})
        if o.id in seen:
            raise PydanticCustomError("altl_value", "object {k}: its id {id} is used twice (by object {first} too)",
                                      {"k": k, "id": o.id, "first": seen[o.id]})
        seen[o.id] = k
    return scene


Name = Annotated[str, AfterValidator(_a_name)]
Version = AfterValidator(_a_version)
scene_ids = AfterValidator(_scene_ids)
