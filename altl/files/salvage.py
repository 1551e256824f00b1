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

import struct
import zlib
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field

from mcap import records as mr
from mcap.exceptions import McapError
from mcap.records import Channel, Chunk, Footer, McapRecord, Message, Metadata, Schema, Statistics
from mcap.stream_reader import breakup_chunk

from altl.files.mcap_records import (
    UNREADABLE,
    BadRecord,
    finished,
    joined_at,
    next_joined,
    parses,
    record_at,
    resume_at,
)
from altl.files.salvage_notes import MAGIC, appended_note, damage_note, missing_note, summary_note

MAX_DAMAGED = 100  # damaged stretches passed over before the rest of a file is given up
SESSION = "/altl/session"  # the message that opens a session: a file holds one
# Why a message's bytes do not decode, given its topic, its encoding, its data and the data of the file's
# session message (None if there is none), or None when they do: a message outside any CRC-checked chunk
# that does not decode is damage, passed over (altl.files.message_damage says which).
Undecodable = Callable[[str, str, bytes, bytes | None], str | None]


@dataclass(frozen=True)
class Damage:
    """A stretch of a file passed over: where it starts, where reading went on, and why. ``topic``: the
    topic of a message passed over whole, its record read but its bytes not decoding (else ``None``)."""

    start: int
    resumed: int
    reason: str
    topic: str | None = None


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
        lost: by topic, the messages the file's own statistics count that were not read (or, without
            statistics, those passed over as not decoding); ``None`` when a stretch of the file is damaged
            and its statistics could not be read, so the loss is not known.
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


def _summary_damaged(data: bytes, footer: Footer, at: int, start: int) -> int:
    """Where the summary section starts (after the data end record, at ``start``, read where it lies: a byte
    lost before it moves it) when it fails the CRC the footer at ``at`` gives it, else 0 (as when it has none)."""
    if not footer.summary_start or not footer.summary_crc:  # no summary, or no CRC computed
        return 0
    start = start or footer.summary_start
    return start if zlib.crc32(data[start:at + 9 + 16]) != footer.summary_crc else 0  # up to the CRC field


def salvage(data: bytes, undecodable: Undecodable | None = None) -> Salvage:
    """Every readable record of ``data`` (which starts with the MCAP magic), and how the file ends.

    A second MCAP file after this one (``cat cut.mcap other.mcap``) is not read: reading stops where it
    starts, after the footer or where this file stops, cut off, and ``trailing`` counts its bytes. A
    message that no chunk's CRC vouches for (one outside any chunk, or in a chunk without a CRC) and that
    ``undecodable`` finds does not decode is damage: passed over, lost, named in the note. One in a chunk
    whose CRC checks was written so, and is kept, for the reader to refuse."""
    found = Salvage()
    records: list[McapRecord] = []
    unvouched: dict[int, tuple[int, int]] = {}  # by id(), the messages no CRC vouches for: where they lie
    at, stop, joined, after_footer, summary = len(MAGIC), "", None, False, 0
    while True:
        if joined_at(data, at):  # cut off between two records, and another file appended there
            joined, stop = at, _stopped(data[:at], at, "cut", BadRecord("cut"))
            break
        try:
            record, content_end, end = record_at(data, at)
            inner = breakup_chunk(record, validate_crc=True) if isinstance(record, Chunk) else [record]
            if end > content_end:  # its length says more than it holds, which altl never writes
                if parses(data, content_end):  # an enlarged length: read on where the record ends
                    found.damage.append(Damage(at, content_end, f"its length field says {end - content_end:,} "
                                               "bytes more than the record holds"))
                    end = content_end
                elif not parses(data, end):  # and it does not end where its length says either
                    raise BadRecord(f"its length field says {end - content_end:,} bytes more than it holds")
        except (BadRecord, *UNREADABLE) as e:
            reason = str(e) if isinstance(e, BadRecord) else f"{type(e).__name__}: {e}"
            resumed = None if len(found.damage) >= MAX_DAMAGED else resume_at(data, at)
            joined = next_joined(data, at + 1, len(data) if resumed is None else resumed)
            if resumed is None or joined is not None:  # the end, or another file: this one stops here
                if joined is not None and at + 9 + int.from_bytes(data[at + 1:at + 9], "little") > joined:
                    e = BadRecord("cut")  # the record runs into the file appended: this one was cut off in it
                stop = _stopped(data if joined is None else data[:joined], at, reason, e)
                break
            if summary:  # past the data end record: the summary (an index, counts) holds no message
                found.summary_start = found.summary_start or summary
            else:
                found.damage.append(Damage(at, resumed, reason[:160]))
            at = resumed
            continue
        joined = next_joined(data, at + 1, end - 1)
        if joined is not None:  # "read" across the start of another file: a record cut off, whatever it parsed to
            stop = _stopped(data[:joined], at, "cut", BadRecord("cut"))
            break
        if isinstance(record, Message) or isinstance(record, Chunk) and not record.uncompressed_crc:
            unvouched.update((id(r), (at, end)) for r in inner if isinstance(r, Message))
        records += [r for r in inner if r is not None]
        summary = end if isinstance(record, mr.DataEnd) else summary
        if isinstance(record, Footer):
            found.summary_start = found.summary_start or _summary_damaged(data, record, at, summary)
            if data[end:end + len(MAGIC)] != MAGIC:
                stop = "it was cut off in its closing magic bytes, after the footer"
            joined, after_footer = (end + len(MAGIC) if len(data) > end + len(MAGIC) else None), True
            break
        at = end
    _sort(found, records, unvouched, undecodable)
    found.trailing = 0 if joined is None else len(data) - joined
    found.read_to_end = not stop
    found.complete = not (stop or found.damage or found.unusable or found.trailing or found.summary_start
                          or found.lost)
    damage = damage_note(found.damage, found.unusable, found.lost) if found.damage or found.unusable else (
        missing_note(found.lost) if found.lost else "")
    found.problem = "; ".join(filter(None, [
        stop, f"before it, {damage}" if stop and damage else damage,
        summary_note(found.summary_start) if found.summary_start else "",
        appended_note(data, joined, after_footer) if joined is not None else ""]))
    return found


def _stopped(data: bytes, at: int, reason: str, e: BaseException) -> str:
    """Why reading stopped for good at ``at``, in words."""
    if finished(data):  # it was finished: not cut off, damaged past reading
        return (f"it is damaged at byte {at} ({reason}), and nothing after it could be read, though the file "
                "ends as a finished one (with the MCAP footer)")
    if at == len(data):
        return "it stops between two records, without the MCAP footer (written by a process that did not finish)"
    if isinstance(e, BadRecord) and str(e).startswith("its length field"):  # runs past the end of the file
        return (f"it was cut off in the middle of a record at byte {at}: the record is longer than "
                f"the {len(data) - at:,} bytes left in the file (written by a process that did not "
                "finish, or cut short)")
    if isinstance(e, BadRecord) and str(e) == "cut" or isinstance(e, (EOFError, struct.error, McapError)):
        return f"it was cut off in the middle of a record at byte {at} (written by a process that did not finish)"
    return f"the record at byte {at} is corrupt ({reason}), and nothing after it could be read"


def _sort(found: Salvage, records: list[McapRecord], unvouched: dict[int, tuple[int, int]],
          undecodable: Undecodable | None) -> None:
    """Sort ``records`` into ``found``; a message keeps its place when its channel is read later. A second
    ``/altl/session`` message is another session's, run together with this one's: it and every record
    after it are left out. A message in ``unvouched`` that does not decode is damage (see ``salvage``)."""
    topics = {r.id: r.topic for r in records if isinstance(r, Channel)}
    sessions = [k for k, r in enumerate(records) if isinstance(r, Message) and topics.get(r.channel_id) == SESSION]
    if len(sessions) > 1:
        found.unusable.append(f"a second {SESSION} message (another session's) and every record after it")
        records = records[:sessions[1]]
    opening = records[sessions[0]] if sessions else None
    session = bytes(opening.data) if isinstance(opening, Message) else None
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
                channel = found.channels[record.channel_id]
                why = undecodable(channel.topic, channel.message_encoding, bytes(record.data), session) \
                    if undecodable and id(record) in unvouched else None
                if why:
                    start, end = unvouched[id(record)]
                    found.damage.append(Damage(start, end, f"a {channel.topic[:80]} message that does not decode: "
                                               f"{why}"[:160], channel.topic))
                else:
                    found.messages.append(record)
            else:  # its channel record was lost or damaged
                found.unusable.append(f"a message on unknown channel {record.channel_id}")
    dropped = Counter(d.topic for d in found.damage if d.topic is not None)
    if stats is None and dropped.total() < len(found.damage):  # a damaged stretch: what it held is not known
        found.lost = None
    elif stats is None and dropped:
        found.lost = dict(dropped)
    elif stats is not None:  # a record removed whole leaves no damage: the counts still tell
        lost, read = {}, Counter(m.channel_id for m in found.messages)
        for channel_id, count in stats.channel_message_counts.items():
            known = found.channels.get(channel_id)
            topic = known.topic if known else f"channel {channel_id}"
            if count > read[channel_id]:
                lost[topic] = count - read[channel_id]
        found.lost = lost
