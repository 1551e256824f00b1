"""What the salvage of an MCAP file found, in words: the damage it read past and what was lost, the bytes
after the file's end (another file appended, or junk), a summary section that fails its CRC."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

MAGIC = b"\x89MCAP0\r\n"


class _Stretch(Protocol):  # a damaged stretch passed over (salvage.Damage)
    @property
    def start(self) -> int: ...
    @property
    def resumed(self) -> int: ...
    @property
    def reason(self) -> str: ...
    @property
    def topic(self) -> str | None: ...


def appended_note(data: bytes, start: int, footer: bool) -> str:
    """The bytes from ``start`` on, not read as this session: after the closing magic (``footer``), or where a
    file cut off stops; nothing MCAP writes, and when they start as an MCAP file does, another file appended."""
    n = len(data) - start
    joined = data[start:].startswith(MAGIC)
    where = "its MCAP footer" if footer else "where it stops"
    return (f"{n:,} byte{'' if n == 1 else 's'} follow {where} (from byte {start} to the end), which were not "
            "read" + (": they start as an MCAP file does, so another file was appended to this one (tail -c "
                      f"+{start + 1} gives it back)" if joined else ""))


def summary_note(start: int) -> str:
    """A summary section (the index at the end of a finished file) that fails the footer's CRC."""
    return (f"its summary section (the index at the end, from byte {start}) fails the footer's CRC, so the "
            "messages were read from the data section alone")


def damage_note(damage: Sequence[_Stretch], unusable: Sequence[str], lost: dict[str, int] | None) -> str:
    """The damage a file was read past, briefly: the first stretch of each kind, and what was lost."""
    parts = []
    stretches = [d for d in damage if d.topic is None]
    if stretches:
        first, n = stretches[0], len(stretches)
        parts.append(f"{n} damaged stretch{'es' if n > 1 else ''} passed over (the first: the record at byte "
                     f"{first.start}, {first.reason}; read on at byte {first.resumed})")
    undecoded = [d for d in damage if d.topic is not None]
    if undecoded:  # whole records, but no chunk's CRC vouches for them: their bytes were damaged
        first, n = undecoded[0], len(undecoded)
        parts.append(f"{n} message{'s' if n > 1 else ''} outside any CRC-checked chunk passed over as damaged "
                     f"(the first: the record at byte {first.start}, {first.reason})")
    if unusable:
        n = len(unusable)
        parts.append(f"{n} record{'s' if n > 1 else ''} left out as unusable ({unusable[0]})")
    if lost:
        n = sum(lost.values())
        topics = ", ".join(f"{k} {topic}" for topic, k in sorted(lost.items()))
        parts.append(f"{n} message{'s' if n > 1 else ''} lost ({topics})")
    elif lost is None:
        parts.append("how many messages were lost cannot be told (the file's statistics are not readable)")
    return "; ".join(parts) + "; the records around the damage are kept"


def missing_note(lost: dict[str, int]) -> str:
    """Messages the file's statistics count that are not in it, though nothing in it is damaged."""
    n = sum(lost.values())
    topics = ", ".join(f"{k} {topic}" for topic, k in sorted(lost.items()))
    return (f"{n} message{'s' if n > 1 else ''} that the file's statistics count {'are' if n > 1 else 'is'} not in "
            f"it ({topics}): records were removed from it")
