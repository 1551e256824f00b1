"""altl's version, in one place (the package metadata and every session file carry it), and whether a
session file's recorded version is a later one than this."""

from __future__ import annotations

import re

__version__ = "0.1.0"


def _release(version: str) -> tuple[int, ...]:
    """The release numbers a version starts with: ``0.2.0rc1`` → ``(0, 2, 0)``; ``()`` if none."""
    found = re.match(r"\d+(?:\.\d+)*", version.strip())
    return tuple(int(part) for part in found.group().split(".")[:8]) if found else ()


def names_release(version: str) -> bool:
    """Whether ``version`` starts with release numbers, as every version altl writes does (``0.1.0``)."""
    return bool(_release(version))


def written_by_newer(recorded: object) -> str | None:
    """``written by altl X, newer than this altl (Y)`` when a file records a later version ``recorded``
    than this one (a later altl may write what this one cannot read); else ``None`` (the same or an
    earlier version, or one that names no release)."""
    if not isinstance(recorded, str):
        return None
    theirs, ours = _release(recorded), _release(__version__)
    if not theirs or theirs <= ours + (0,) * (len(theirs) - len(ours)):
        return None
    return f"written by altl {recorded[:40]}, newer than this altl ({__version__})"
