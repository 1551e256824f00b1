"""Reading session files back, finished or cut off, and recovering cut-off ones.

The reader reads records in file order and stops at the first one that is cut off or corrupt, so a
file left by a crashed process gives every message written before the crash. Every message is
checked against its topic's dataclass as it is read: a malformed one is a ``SessionFileError``
naming the message and the field, never a crash further on.

Only regular files are read (a FIFO would block, ``/dev/zero`` never ends), and at most
``MAX_SESSION_BYTES`` of them.
"""

from __future__ import annotations

import io
import json
import struct
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, BinaryIO

from mcap.decoder import DecoderFactory
from mcap.exceptions import McapError, RecordLengthLimitExceeded
from mcap.records import Channel, Message, Metadata, Schema
from mcap.stream_reader import StreamReader
from zstandard import ZstdError

from altl.core.version import __version__
from altl.errors import SessionFileError
from altl.files.message_check import MalformedMessage, parse_message
from altl.files.recording import discard, open_new, os_error, writer_for
from altl.files.regular import NotRegular, TooLarge, read_regular

# A session of the paper's length is ~10 KiB and a long taught session well under 1 MiB; a file
# larger than this is not a session, and reading it whole would only exhaust memory.
MAX_SESSION_BYTES = 256 * 1024 * 1024
MAGIC = b"\x89MCAP0\r\n"
# What a cut-off or corrupt record can raise inside mcap's stream reader: its own errors, short reads
# in struct.unpack, bad UTF-8 in a cut string, failed chunk decompression (zstd/lz4 raise these).
_UNREADABLE = (McapError, struct.error, ValueError, EOFError, RuntimeError, MemoryError, OverflowError,
               ZstdError)


class JsonDecoderFactory(DecoderFactory):
    """Decodes ``json`` channels for mcap's ``iter_decoded_messages`` (mcap ships no JSON decoder)."""

    def decoder_for(self, message_encoding: str, schema: Schema | None) -> Callable[[bytes], Any] | None:
        return json.loads if message_encoding == "json" else None


@dataclass(frozen=True)
class _Salvage:
    """Every complete record of an MCAP file, in file order, and how the file ends."""

    schemas: dict[int, Schema]
    channels: dict[int, Channel]
    messages: list[Message]
    metadata: list[Metadata]
    complete: bool
    problem: str  # "" when complete
    read_to_end: bool = False  # damaged, but read to its footer: records were passed over, not cut off


def _salvage(data: bytes, name: str) -> _Salvage:
    if not data:
        raise SessionFileError(f"{name}: the file is empty (0 bytes); it is not a session file")
    if not data.startswith(MAGIC):
        raise SessionFileError(f"{name}: not an MCAP file (it does not start with the MCAP magic bytes)")
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    messages: list[Message] = []
    metadata: list[Metadata] = []
    skipped: list[str] = []  # corrupt records passed over, with the complete records after them kept
    lost: list[str] = []  # intact records that cannot be used (their channel or schema is missing)
    end = base = len(MAGIC)  # offset just past the last complete record; where this stretch of reading began
    while True:
        stream = io.BytesIO(data[base:])
        try:
            # A record longer than the whole file is cut off or corrupt: don't allocate for it. The
            # reader stops by itself after the footer and the closing magic.
            reader = StreamReader(stream, skip_magic=True, validate_crcs=True, record_size_limit=len(data))
            for record in reader.records:
                if isinstance(record, Schema):
                    schemas.setdefault(record.id, record)  # the summary section repeats them
                elif isinstance(record, Channel):
                    if record.schema_id and record.schema_id not in schemas:
                        lost.append(f"channel {record.id} names unknown schema {record.schema_id}")
                    else:
                        channels.setdefault(record.id, record)
                elif isinstance(record, Message):
                    if record.channel_id in channels:
                        messages.append(record)
                    else:  # its channel record was lost or damaged
                        lost.append(f"a message on unknown channel {record.channel_id}")
                elif isinstance(record, Metadata):
                    metadata.append(record)
                end = base + stream.tell()
        except _UNREADABLE as e:
            after = _next_record(data, end)
            if after is None or isinstance(e, RecordLengthLimitExceeded) or len(skipped) >= MAX_SKIPPED:
                return _Salvage(schemas, channels, messages, metadata, False,
                                _cut_off(data, end, base + stream.tell(), e, skipped, lost))
            # A damaged record whose length is intact: pass over it, so that one flipped bit costs one
            # message and not the rest of the session.
            skipped.append(f"byte {end} ({type(e).__name__}: {e})")
            end = base = after
            continue
        if skipped or lost:
            return _Salvage(schemas, channels, messages, metadata, False, _damage(skipped, lost), read_to_end=True)
        return _Salvage(schemas, channels, messages, metadata, True, "")


def _damage(skipped: list[str], lost: list[str]) -> str:
    """The damage a file was read past, briefly (the first of each kind)."""
    parts = []
    if skipped:
        parts.append(f"{len(skipped)} corrupt record{'s' if len(skipped) > 1 else ''} passed over (the first at "
                     f"{skipped[0][:160]})")
    if lost:
        parts.append(f"{len(lost)} record{'s' if len(lost) > 1 else ''} left out as unusable ({lost[0]})")
    return "; ".join(parts) + "; the records around the damage are kept"


MAX_SKIPPED = 100  # corrupt records passed over before the rest of a file is given up


def _next_record(data: bytes, at: int) -> int | None:
    """Where the record after the one at ``at`` starts, by its length field (opcode, then 8 bytes of
    length); ``None`` when that would not leave room for the closing magic."""
    if at + 9 > len(data):
        return None
    after = at + 9 + int.from_bytes(data[at + 1:at + 9], "little")
    return after if after + len(MAGIC) <= len(data) else None


def _cut_off(data: bytes, end: int, reached: int, e: BaseException, skipped: list[str], lost: list[str]) -> str:
    """How a file whose reading stopped after byte ``end`` ends, in words."""
    if isinstance(e, RecordLengthLimitExceeded):  # its length runs past the end of the file
        problem = (f"it was cut off in the middle of a record at byte {end}: the record is longer than "
                   f"the {len(data) - end:,} bytes left in the file (written by a process that did not "
                   "finish, or cut short)")
    elif reached < len(data):
        problem = f"the record at byte {end} is corrupt ({type(e).__name__}: {e})"
    elif end == len(data):
        problem = "it stops between two records, without the MCAP footer (written by a process that did not finish)"
    else:
        problem = f"it was cut off in the middle of a record at byte {end} (written by a process that did not finish)"
    return problem + (f"; before it, {_damage(skipped, lost)}" if skipped or lost else "")


@dataclass(frozen=True)
class SessionRecord:
    """The readable part of a session file.

    Attributes:
        path: the file it was read from.
        messages: ``(topic, decoded JSON)`` of every complete message, in file order.
        complete: whether the file was finished (it ends with the MCAP footer and magic).
        end_note: one sentence on how the file ends, for the user.
    """

    path: str
    messages: list[tuple[str, dict[str, Any]]]
    complete: bool
    end_note: str

    @property
    def session(self) -> dict[str, Any]:
        """The ``/altl/session`` message: task, scene, options, seed… (``read_session`` checks it exists)."""
        return self.by_topic("/altl/session")[0]

    def by_topic(self, topic: str) -> list[dict[str, Any]]:
        """The messages of ``topic``, in file order."""
        return [message for t, message in self.messages if t == topic]


def _too_big(name: object) -> SessionFileError:
    return SessionFileError(f"{name}: larger than {MAX_SESSION_BYTES // 2**20} MiB, so not a session file "
                            "altl wrote; altl does not read it")


def _read_bytes(source: str | Path | BinaryIO) -> tuple[bytes, str]:
    """The whole file, refused unless it is a regular file of at most ``MAX_SESSION_BYTES``."""
    if not isinstance(source, (str, Path)):
        data = source.read(MAX_SESSION_BYTES + 1)
        name = getattr(source, "name", "<stream>")
        if len(data) > MAX_SESSION_BYTES:
            raise _too_big(name)
        return data, name
    try:
        return read_regular(source, MAX_SESSION_BYTES), str(source)
    except OSError as e:
        raise os_error(source, "read the file", e) from None
    except ValueError:  # a NUL byte in the name
        raise SessionFileError(f"{source!r}: not a file name (it holds a NUL byte)") from None
    except NotRegular as e:
        raise SessionFileError(f"{source}: is {e}, not a session file (altl reads regular files only)") from None
    except TooLarge:
        raise _too_big(source) from None


def read_session(source: str | Path | BinaryIO) -> SessionRecord:
    """Read a session file, finished or cut off, keeping every complete message in file order.

    Raises:
        SessionFileError: the file is not a regular file, too large, empty or not MCAP; a message
            does not have its topic's shape; or it holds no ``/altl/session`` message.
    """
    data, name = _read_bytes(source)
    found = _salvage(data, name)
    messages: list[tuple[str, dict[str, Any]]] = []
    problem = found.problem
    for k, record in enumerate(found.messages, start=1):
        channel = found.channels[record.channel_id]
        if channel.message_encoding != "json":
            continue
        try:
            messages.append((channel.topic, parse_message(channel.topic, record.data)))
        except MalformedMessage as e:
            raise SessionFileError(f"{name}: message {k} ({channel.topic}) is malformed: {e}") from None
    n, s = len(messages), "" if len(messages) == 1 else "s"
    if found.read_to_end:
        note = f"the file is read to its end, {n} message{s} in all, but it is damaged: {problem}"
    else:
        note = f"the file ends after {n} message{s}; {problem}" if problem else f"the file is complete: {n} message{s}"
    if not any(topic == "/altl/session" for topic, _ in messages):
        raise SessionFileError(f"{name}: holds no /altl/session message, so it is not a readable session ({note})")
    return SessionRecord(name, messages, found.complete and not problem, note)


def recover(broken: str | Path, fixed: str | Path) -> int:
    """Copy every complete message of ``broken`` into a new, finished MCAP file at ``fixed``.

    Schemas, channels, log and publish times, sequence numbers and metadata are kept. Returns the
    number of messages copied. Raises ``SessionFileError`` if ``broken`` is empty or not MCAP, if
    ``fixed`` exists, or if it cannot be written (a full disk): then the part written is removed,
    so that a retry is not blocked by it.
    """
    found = _salvage(*_read_bytes(broken))
    stream = open_new(Path(fixed))
    done = False
    try:
        writer = writer_for(stream)
        writer.start(profile="", library=f"altl/{__version__} recover")
        for record in found.metadata:
            writer.add_metadata(record.name, record.metadata)
        schema_ids = {old: writer.register_schema(s.name, s.encoding, s.data) for old, s in found.schemas.items()}
        channel_ids = {
            old: writer.register_channel(c.topic, c.message_encoding, schema_ids.get(c.schema_id, 0), c.metadata)
            for old, c in found.channels.items()
        }
        for m in found.messages:
            writer.add_message(channel_ids[m.channel_id], m.log_time, m.data, m.publish_time, m.sequence)
        writer.finish()
        stream.close()  # flushes the last buffered bytes: a full disk shows here
        done = True
    except OSError as e:
        raise os_error(fixed, "write the recovered file", e) from None
    finally:
        if not done:
            discard(stream, Path(fixed))
    return len(found.messages)
