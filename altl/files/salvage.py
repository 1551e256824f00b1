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
import zlib
from collections import Counter
from dataclasses import dataclass, field

from mcap import records as mr
from mcap.data_stream import ReadDataStream
from mcap.exceptions import McapError
from mcap.opcode import Opcode
from mcap.records import Channel, Chunk, Footer, Header, McapRecord, Message, Metadata, Schema, Statistics
from mcap.stream_reader import breakup_chunk
from zstandard import ZstdError

from altl.files.salvage_notes import MAGIC, appended_note, damage_note, summary_note

# What a corrupt record can raise inside mcap's record readers: its own errors, short reads in
# struct.unpack, bad UTF-8 in a string, failed chunk decompression (zstd/lz4 raise these).
_UNREADABLE = (McapError, struct.error, ValueError, EOFError, RuntimeError, MemoryError, OverflowError,
               ZstdError)
_READERS = {Opcode.ATTACHMENT: mr.Attachment.read, Opcode.ATTACHMENT_INDEX: mr.AttachmentIndex.read,
            Opcode.CHANNEL: Channel.read, Opcode.CHUNK: Chunk.read, Opcode.CHUNK_INDEX: mr.ChunkIndex.read,
            Opcode.DATA_END: mr.DataEnd.read, Opcode.FOOTER: Footer.read, Opcode.HEADER: Header.read,
            Opcode.MESSAGE_INDEX: mr.MessageIndex.read, Opcode.METADATA: Metadata.read,
            Opcode.METADATA_INDEX: mr.MetadataIndex.read, Opcode.SCHEMA: Schema.read,
            Opcode.STATISTICS: Statistics.read, Opcode.SUMMARY_OFFSET: mr.SummaryOffset.read}
# Where a record may start: a known opcode (the header only opens a file) with a length under 4 GiB.
_START = re.compile(rb"(?=[\x02-\x0f][\x00-\xff]{4}\x00{4})", re.DOTALL)
MAX_DAMAGED = 100  # damaged stretches passed over before the rest of a file is given up
SESSION = "/altl/session"  # the message that opens a session: a file holds one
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
        trailing: how many bytes follow the footer's closing magic (another file appended, or junk), or
            follow the place where a file cut off stops and another MCAP file starts: not read, and the
            file is not complete.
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
    summary_start: int = 0  # where the summary section starts, when it fails its CRC (else 0)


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


def _joined(data: bytes, at: int) -> bool:
    """Whether another MCAP file starts at ``at``: its magic, then a header record that reads."""
    if not data.startswith(MAGIC, at) or data[at + len(MAGIC):at + len(MAGIC) + 1] != bytes([Opcode.HEADER]):
        return False
    try:
        return isinstance(_record_at(data, at + len(MAGIC))[0], Header)
    except (_Bad, *_UNREADABLE):
        return False


def _next_joined(data: bytes, start: int, end: int) -> int | None:
    """Where the first file appended after ``start`` begins, if it begins before ``end``."""
    at = data.find(MAGIC, start, end + len(MAGIC))
    while at >= 0 and not _joined(data, at):
        at = data.find(MAGIC, at + 1, end + len(MAGIC))
    return None if at < 0 else at


def _summary_damaged(data: bytes, footer: Footer, at: int, start: int) -> int:
    """Where the summary section starts (after the data end record, at ``start``, read where it lies: a byte
    lost before it moves it) when it fails the CRC the footer at ``at`` gives it, else 0 (as when it has none)."""
    if not footer.summary_start or not footer.summary_crc:  # no summary, or no CRC computed
        return 0
    start = start or footer.summary_start
    return start if zlib.crc32(data[start:at + 9 + 16]) != footer.summary_crc else 0  # up to the CRC field


def salvage(data: bytes) -> Salvage:
    """Every readable record of ``data`` (which starts with the MCAP magic), and how the file ends.

    A second MCAP file after this one (``cat cut.mcap other.mcap``) is not read: reading stops where it
    starts, after the footer or where this file stops, cut off, and ``trailing`` counts its bytes."""
    found = Salvage()
    records: list[McapRecord] = []
    at, stop, joined, after_footer, summary = len(MAGIC), "", None, False, 0
    while True:
        if _joined(data, at):  # cut off between two records, and another file appended there
            joined, stop = at, _stopped(data[:at], at, "cut", _Bad("cut"))
            break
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
            joined = _next_joined(data, at + 1, len(data) if resumed is None else resumed)
            if resumed is None or joined is not None:  # the end, or another file: this one stops here
                if joined is not None and at + 9 + int.from_bytes(data[at + 1:at + 9], "little") > joined:
                    e = _Bad("cut")  # the record runs into the file appended: this one was cut off in it
                stop = _stopped(data if joined is None else data[:joined], at, reason, e)
                break
            found.damage.append(Damage(at, resumed, reason[:160]))
            at = resumed
            continue
        joined = _next_joined(data, at + 1, end - 1)
        if joined is not None:  # "read" across the start of another file: a record cut off, whatever it parsed to
            stop = _stopped(data[:joined], at, "cut", _Bad("cut"))
            break
        records += [r for r in inner if r is not None]
        summary = end if isinstance(record, mr.DataEnd) else summary
        if isinstance(record, Footer):
            found.summary_start = _summary_damaged(data, record, at, summary)
            if data[end:end + len(MAGIC)] != MAGIC:
                stop = "it was cut off in its closing magic bytes, after the footer"
            joined, after_footer = (end + len(MAGIC) if len(data) > end + len(MAGIC) else None), True
            break
        at = end
    _sort(found, records)
    found.trailing = 0 if joined is None else len(data) - joined
    found.read_to_end = not stop
    found.complete = not (stop or found.damage or found.unusable or found.trailing or found.summary_start)
    damage = damage_note(found.damage, found.unusable, found.lost) if found.damage or found.unusable else ""
    found.problem = "; ".join(filter(None, [
        stop, f"before it, {damage}" if stop and damage else damage,
        summary_note(found.summary_start) if found.summary_start else "",
        appended_note(data, joined, after_footer) if joined is not None else ""]))
    return found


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
    """Sort ``records`` into ``found``; a message keeps its place when its channel is read later. A second
    ``/altl/session`` message is another session's, run together with this one's: it and every record
    after it are left out."""
    topics = {r.id: r.topic for r in records if isinstance(r, Channel)}
    sessions = [k for k, r in enumerate(records) if isinstance(r, Message) and topics.get(r.channel_id) == SESSION]
    if len(sessions) > 1:
        found.unusable.append(f"a second {SESSION} message (another session's) and every record after it")
        records = records[:sessions[1]]
    stats: Statistics | None = None
    for record in records:
        if isinstance(record, Schema):
            found.schemas.setdefault(record.id, record)  # the summary section repeats them
        elif isinstance(record, Channel):
            found.channels.setdefault(record.id, record)
        elif isinstance(record, Metadata):
            found.metadata.append(record)
        elif isinstance(record, Statistics) and not found.summary_start:  # a damaged summary counts nothing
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
