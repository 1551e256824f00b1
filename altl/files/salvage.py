"""Salvaging the records of an MCAP file that may be cut off or damaged anywhere.

Records are read one at a time in file order, each strictly within its length field. A record that
cannot be read is passed over: by its length field when the record after it parses there, otherwise
by scanning forward for the next place where a record parses and is followed by a plausible one (a
chunk's CRC must check), so a flipped bit in a length field costs that record, not the rest of the
file. Reading stops for good only where nothing after the damage parses: at a real cut (a file
left by a crashed process), or, in a file that ends with the MCAP footer, at damage nothing can be
read past. Channels and schemas are matched to messages at the end, so those that the summary
section repeats stand in for a damaged copy at the start.
"""

from __future__ import annotations

import io
import re
import struct
from collections import Counter
from dataclasses import dataclass, field

from mcap.data_stream import ReadDataStream
from mcap.exceptions import McapError
from mcap.opcode import Opcode
from mcap.records import (
    Attachment,
    AttachmentIndex,
    Channel,
    Chunk,
    ChunkIndex,
    DataEnd,
    Footer,
    Header,
    McapRecord,
    Message,
    MessageIndex,
    Metadata,
    MetadataIndex,
    Schema,
    Statistics,
    SummaryOffset,
)
from mcap.stream_reader import breakup_chunk
from zstandard import ZstdError

MAGIC = b"\x89MCAP0\r\n"
# What a corrupt record can raise inside mcap's record readers: its own errors, short reads in
# struct.unpack, bad UTF-8 in a string, failed chunk decompression (zstd/lz4 raise these).
_UNREADABLE = (McapError, struct.error, ValueError, EOFError, RuntimeError, MemoryError, OverflowError,
               ZstdError)
_READERS = {Opcode.ATTACHMENT: Attachment.read, Opcode.ATTACHMENT_INDEX: AttachmentIndex.read,
            Opcode.CHANNEL: Channel.read, Opcode.CHUNK: Chunk.read, Opcode.CHUNK_INDEX: ChunkIndex.read,
            Opcode.DATA_END: DataEnd.read, Opcode.FOOTER: Footer.read, Opcode.HEADER: Header.read,
            Opcode.MESSAGE_INDEX: MessageIndex.read,
            Opcode.METADATA: Metadata.read, Opcode.METADATA_INDEX: MetadataIndex.read, Opcode.SCHEMA: Schema.read,
            Opcode.STATISTICS: Statistics.read, Opcode.SUMMARY_OFFSET: SummaryOffset.read}
# Where a record may start: a known opcode (the header only opens a file) with a length under 4 GiB.
_START = re.compile(rb"(?=[\x02-\x0f][\x00-\xff]{4}\x00{4})", re.DOTALL)
MAX_DAMAGED = 100  # damaged stretches passed over before the rest of a file is given up
_FOOTER_BYTES = 9 + 20  # opcode, length, summary start, summary offset start, summary CRC


class _Bad(Exception):
    """A record that cannot be one: the reason in words."""


@dataclass(frozen=True)
class Damage:
    """A stretch of a file passed over: where it starts, where reading went on, and why."""

    start: int
    resumed: int
    reason: str


@dataclass
class Salvage:
    """Every readable record of an MCAP file, in file order, and how the file ends.

    Attributes:
        complete: read to its footer without damage, and nothing after it.
        read_to_end: read to its footer, with damage passed over (``damage`` says where).
        trailing: how many bytes follow the footer's closing magic (another file appended, or junk):
            not read, and the file is not complete.
        problem: how the file ends or is damaged, in words ("" when complete).
        lost: by topic, the messages the file's own statistics count that were not read; ``None``
            when the file is damaged and its statistics could not be read, so the loss is not known.
    """

    schemas: dict[int, Schema] = field(default_factory=dict)
    channels: dict[int, Channel] = field(default_factory=dict)
    messages: list[Message] = field(default_factory=list)
    metadata: list[Metadata] = field(default_factory=list)
    damage: list[Damage] = field(default_factory=list)
    unusable: list[str] = field(default_factory=list)  # intact records whose channel or schema is missing
    lost: dict[str, int] | None = field(default_factory=dict)
    complete: bool = False
    read_to_end: bool = False
    trailing: int = 0
    problem: str = ""


def _record_at(data: bytes, at: int) -> tuple[McapRecord | None, int, int]:
    """The record starting at ``at``, where its content ends, and where its length field ends it."""
    if at + 9 > len(data):
        raise _Bad("cut")
    opcode, length = data[at], int.from_bytes(data[at + 1:at + 9], "little")
    end = at + 9 + length
    if end > len(data):
        raise _Bad(f"its length field says {length:,} bytes, more than the {len(data) - at - 9:,} left in the file")
    body = ReadDataStream(io.BytesIO(data[at + 9:end]))
    if opcode == Opcode.MESSAGE:
        record: McapRecord | None = Message.read(body, length)
    elif opcode in _READERS:
        record = _READERS[Opcode(opcode)](body)
    elif opcode >= 0x80:  # a private record, which MCAP lets a reader pass over
        record = None
    else:
        raise _Bad(f"opcode {opcode:#04x} is no MCAP record")
    return record, at + 9 + body.count, end


def _parses(data: bytes, at: int) -> bool:
    """Whether a whole record (a chunk with its CRC checked) starts at ``at`` and is followed by the
    closing magic, the end of the file, or the head of another record."""
    if at == len(data):
        return True
    if not _START.match(data, at):
        return False
    end = at + 9 + int.from_bytes(data[at + 1:at + 9], "little")
    if data[at] == Opcode.FOOTER:
        followed = data[end:end + len(MAGIC)] == MAGIC
    else:  # checked before the record is read, which is the costly part
        followed = end + 9 > len(data) >= end or (end + 9 <= len(data) and 0x02 <= data[end] <= 0x0F
                                                  and data[end + 5:end + 9] == b"\0\0\0\0")
    if not followed:
        return False
    try:
        record, _, _ = _record_at(data, at)
        if isinstance(record, Chunk):
            breakup_chunk(record, validate_crc=True)
    except (_Bad, *_UNREADABLE):
        return False
    return True


def _resume(data: bytes, at: int) -> int | None:
    """Where to read on after the unreadable record at ``at``: after it by its length field when a
    record parses there, else the next place forward where one does; ``None`` if none does."""
    if at + 9 <= len(data):
        after = at + 9 + int.from_bytes(data[at + 1:at + 9], "little")
        if after <= len(data) - len(MAGIC) and _parses(data, after):
            return after
    for match in _START.finditer(data, at + 1):
        if _parses(data, match.start()):
            return match.start()
    return None


def _finished(data: bytes) -> bool:
    """Whether the file ends as a finished MCAP file does: a footer record, then the magic."""
    at = len(data) - len(MAGIC) - _FOOTER_BYTES
    return (at >= len(MAGIC) and data.endswith(MAGIC) and data[at] == Opcode.FOOTER
            and data[at + 1:at + 9] == (20).to_bytes(8, "little"))


def salvage(data: bytes) -> Salvage:
    """Every readable record of ``data`` (which starts with the MCAP magic), and how the file ends."""
    found = Salvage()
    records: list[McapRecord] = []
    at, stop = len(MAGIC), ""
    while True:
        try:
            record, content_end, end = _record_at(data, at)
            inner = breakup_chunk(record, validate_crc=True) if isinstance(record, Chunk) else [record]
            if end > content_end:  # its length says more than it holds, which altl never writes
                if _parses(data, content_end):  # an enlarged length: read on where the record ends
                    found.damage.append(Damage(at, content_end, f"its length field says {end - content_end:,} "
                                               "bytes more than the record holds"))
                    end = content_end
                elif not _parses(data, end):  # and it does not end where its length says either
                    raise _Bad(f"its length field says {end - content_end:,} bytes more than it holds")
        except (_Bad, *_UNREADABLE) as e:
            reason = str(e) if isinstance(e, _Bad) else f"{type(e).__name__}: {e}"
            resumed = None if len(found.damage) >= MAX_DAMAGED else _resume(data, at)
            if resumed is None:
                stop = _stopped(data, at, reason, e)
                break
            found.damage.append(Damage(at, resumed, reason[:160]))
            at = resumed
            continue
        records += [r for r in inner if r is not None]
        at = end
        if isinstance(record, Footer):
            if data[at:at + len(MAGIC)] != MAGIC:
                stop = "it was cut off in its closing magic bytes, after the footer"
            found.trailing = max(0, len(data) - at - len(MAGIC))
            break
    _sort(found, records)
    found.read_to_end = not stop
    found.complete = not stop and not found.damage and not found.unusable and not found.trailing
    found.problem = stop + (f"; before it, {damage_note(found)}" if stop and (found.damage or found.unusable)
                            else "" if stop else damage_note(found) if found.damage or found.unusable else "")
    if found.trailing:
        found.problem = "; ".join(filter(None, [found.problem, _trailing_note(data, found.trailing)]))
    return found


def _trailing_note(data: bytes, n: int) -> str:
    """The bytes after a file's closing magic, in words: nothing MCAP writes, so not read as this session."""
    start = len(data) - n
    joined = data[start:].startswith(MAGIC)
    return (f"{n:,} byte{'' if n == 1 else 's'} follow its MCAP footer (from byte {start} to the end), which were "
            "not read" + (": they start as an MCAP file does, so another file was appended to this one (tail -c "
                          f"+{start + 1} gives it back)" if joined else ""))


def _stopped(data: bytes, at: int, reason: str, e: BaseException) -> str:
    """Why reading stopped for good at ``at``, in words."""
    if _finished(data):  # it was finished: not cut off, damaged past reading
        return (f"it is damaged at byte {at} ({reason}), and nothing after it could be read, though the file "
                "ends as a finished one (with the MCAP footer)")
    if at == len(data):
        return "it stops between two records, without the MCAP footer (written by a process that did not finish)"
    if isinstance(e, _Bad) and str(e).startswith("its length field"):  # runs past the end of the file
        return (f"it was cut off in the middle of a record at byte {at}: the record is longer than "
                f"the {len(data) - at:,} bytes left in the file (written by a process that did not "
                "finish, or cut short)")
    if isinstance(e, _Bad) and str(e) == "cut" or isinstance(e, (EOFError, struct.error, McapError)):
        return f"it was cut off in the middle of a record at byte {at} (written by a process that did not finish)"
    return f"the record at byte {at} is corrupt ({reason}), and nothing after it could be read"


def _sort(found: Salvage, records: list[McapRecord]) -> None:
    """Sort ``records`` into ``found``; a message keeps its place when its channel is read later."""
    stats: Statistics | None = None
    for record in records:
        if isinstance(record, Schema):
            found.schemas.setdefault(record.id, record)  # the summary section repeats them
        elif isinstance(record, Channel):
            found.channels.setdefault(record.id, record)
        elif isinstance(record, Metadata):
            found.metadata.append(record)
        elif isinstance(record, Statistics):
            stats = stats or record
    for channel in list(found.channels.values()):
        if channel.schema_id and channel.schema_id not in found.schemas:
            found.unusable.append(f"channel {channel.id} names unknown schema {channel.schema_id}")
            del found.channels[channel.id]
    seen: set[tuple[int, int, int, bytes]] = set()
    for record in records:
        if isinstance(record, Message):
            key = (record.channel_id, record.sequence, record.log_time, bytes(record.data))
            if key in seen:  # a record written twice (altl's log times never repeat): once is the message
                found.unusable.append(f"a message repeated (channel {record.channel_id}, log time {record.log_time})")
            elif record.channel_id in found.channels:
                seen.add(key)
                found.messages.append(record)
            else:  # its channel record was lost or damaged
                found.unusable.append(f"a message on unknown channel {record.channel_id}")
    if stats is None and found.damage:
        found.lost = None
    elif stats is not None and (found.damage or found.unusable):
        lost, read = {}, Counter(m.channel_id for m in found.messages)
        for channel_id, count in stats.channel_message_counts.items():
            known = found.channels.get(channel_id)
            topic = known.topic if known else f"channel {channel_id}"
            if count > read[channel_id]:
                lost[topic] = count - read[channel_id]
        found.lost = lost


def damage_note(found: Salvage) -> str:
    """The damage a file was read past, briefly: the first stretch of each kind, and what was lost."""
    parts = []
    if found.damage:
        first, n = found.damage[0], len(found.damage)
        parts.append(f"{n} damaged stretch{'es' if n > 1 else ''} passed over (the first: the record at byte "
                     f"{first.start}, {first.reason}; read on at byte {first.resumed})")
    if found.unusable:
        n = len(found.unusable)
        parts.append(f"{n} record{'s' if n > 1 else ''} left out as unusable ({found.unusable[0]})")
    if found.lost:
        n = sum(found.lost.values())
        topics = ", ".join(f"{k} {topic}" for topic, k in sorted(found.lost.items()))
        parts.append(f"{n} message{'s' if n > 1 else ''} lost ({topics})")
    elif found.lost is None:
        parts.append("how many messages were lost cannot be told (the file's statistics are not readable)")
    return "; ".join(parts) + "; the records around the damage are kept"
