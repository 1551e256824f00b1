"""Text from elsewhere shown as one line: what a plug-in says, or a session file from elsewhere holds.

A plug-in's exception message, a ``Quit`` reason or a recorded ``teacher_id`` may hold anything: a
newline that breaks altl's one-line errors, an escape sequence the terminal would obey, millions of
characters. Where altl shows such a text it shows ``one_line(text)``: control characters written as
Python writes them in a string literal (``\\n``, ``\\x1b``), cut with "…". The records keep the text
whole; only what is shown is made so.
"""

from __future__ import annotations

import re
from typing import TypeGuard

SHOWN = 300  # the most characters of a text from elsewhere that a line quotes
QUIT_SHOWN = 1000  # of a teacher's reason for quitting: the oracle's names every object it tried to stack
# C0 and C1 controls and DEL, the line and paragraph separators, and lone surrogates (bytes that were
# not UTF-8, read with errors="surrogateescape"): none of them can be shown as themselves
CONTROL = re.compile("[\x00-\x1f\x7f-\x9f\u2028\u2029\ud800-\udfff]")


def escaped(match: re.Match[str]) -> str:
    """The character ``match`` found, as a string literal writes it (``\\n``, ``\\x1b``, ``\\udcff``)."""
    return match.group().encode("unicode_escape").decode("ascii")


def one_line(text: str, limit: int = SHOWN) -> str:
    """``text`` as one printable line of at most ``limit`` characters: every control character
    escaped, the rest cut, with "…" where it was cut (only the first ``limit`` characters are looked
    at, so a text of megabytes costs no more than a short one)."""
    head = CONTROL.sub(escaped, text[: limit + 1])
    return head if len(head) <= limit else head[: limit - 1] + "…"


def has_control(text: str) -> bool:
    """Whether ``text`` holds a character ``one_line`` would escape."""
    return CONTROL.search(text) is not None


def is_name(value: object) -> TypeGuard[str]:
    """Whether ``value`` can name something altl records and shows (a teacher, its id, a strategy):
    a string with more than spaces in it and no control character."""
    return isinstance(value, str) and bool(value.strip()) and not has_control(value)
