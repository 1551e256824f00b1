"""Reading session files back, finished, cut off or damaged, and recovering those read in part.

The reader (``altl.files.salvage``) keeps every record it can read in file order and passes over
damage, so a file left by a crashed process gives every message written before the crash, and a
flipped bit costs one record: a message no chunk's CRC vouches for that does not decode is damage too
(``altl.files.message_damage``). Every message is checked against its topic's dataclass as it is read:
a malformed one left (the session's, or one a good CRC vouches for) is a ``SessionFileError`` naming the
message and the field, never a crash further on.

Only regular files are read (a FIFO would block, ``/dev/zero`` never ends), and at most
``MAX_SESSION_BYTES`` of them.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, BinaryIO

from mcap.decoder import DecoderFactory
from mcap.records import Schema

from altl.core.version import __version__, written_by_newer
from altl.errors import SessionFileError
from altl.files.message_check import MalformedMessage, parse_message
from altl.files.message_damage import recorded_version, undecodable
from altl.files.recording import STOPPED, discard, open_new, os_error, writer_for
from altl.files.regular import NotRegular, TooLarge, read_regular
from altl.files.salvage import MAGIC, Salvage, salvage

__all__ = ["MAGIC", "JsonDecoderFactory", "SessionRecord", "read_session", "recover"]

# A session of the paper's length is ~10 KiB and a long taught session well under 1 MiB; a file
# larger than this is not a session, and reading it whole would only exhaust memory.
MAX_SESSION_BYTES = 256 * 1024 * 1024
# The metadata record ``recover`` adds when the file it copies was read in part: the reader reads it
# back, so a recovered file still says that it is not a whole session.
RECOVERED = "altl_recovered"


class JsonDecoderFactory(DecoderFactory):
    """Decodes ``json`` channels for mcap's ``iter_decoded_messages`` (mcap ships no JSON decoder)."""

    def decoder_for(self, message_encoding: str, schema: Schema | None) -> Callable[[bytes], Any] | None:
        return json.loads if message_encoding == "json" else None


def _salvage(data: bytes, name: str) -> Salvage:
    if not data:
        raise SessionFileError(f"{name}: the file is empty (0 bytes); it is not a session file")
    if not data.startswith(MAGIC):
        raise SessionFileError(f"{name}: not an MCAP file (it does not start with the MCAP magic bytes)")
    return salvage(data, undecodable)  # the reader and recover pass over the same damaged messages


@dataclass(frozen=True)
class SessionRecord:
    """The readable part of a session file.

    Attributes:
        path: the file it was read from.
        messages: ``(topic, decoded JSON)`` of every complete message, in file order.
        complete: whether the file was finished (it ends with the MCAP footer and magic) and read
            whole, without damage, and was not recovered from a file read in part.
        end_note: one sentence on how the file ends, for the user.
        damaged: whether records were passed over inside the file (not only cut off at its end).
        lost: by topic, the messages the file's own statistics count that could not be read; ``None``
            when it is damaged and its statistics are lost too, so the loss cannot be counted.
        seconds: the session's own time as recorded, from the log time of its first readable message
            to that of its last (the clock of the process that recorded it; a person's thinking included).
        stopped: when a signal stopped the session or an error ended it (its ``altl_stopped``
            record), which, in words: ``interrupted (Ctrl-C)``, ``terminated (SIGTERM)``, ``hung up
            (SIGHUP)``, ``output closed (SIGPIPE)``, or the error (``RuntimeError: …``); else ``None``.
        fields: by topic, the fields its JSON schema declares: those the altl version that wrote the
            file knew, so that a declared field a message lacks was ``None`` (the writer leaves ``None``
            out). A topic whose schema is missing or unreadable is absent.
    """

    path: str
    messages: list[tuple[str, dict[str, Any]]]
    complete: bool
    end_note: str
    damaged: bool = False
    lost: dict[str, int] | None = field(default_factory=dict)
    seconds: float = 0.0
    stopped: str | None = None
    fields: dict[str, frozenset[str]] = field(default_factory=dict)
    stopped_by: str = "signal"  # what ``stopped`` is: a ``signal`` or an ``error``
    started: float = 0.0  # the log time of its first readable message, in seconds since the epoch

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
    """Read a session file, finished, cut off or damaged, keeping every readable message in file order.

    A file written by ``recover`` from one read in part is not complete either: its note says what
    the file it was recovered from lost.

    Raises:
        SessionFileError: the file is not a regular file, too large, empty or not MCAP; a message
            does not have its topic's shape; or it holds no ``/altl/session`` message in JSON.
    """
    data, name = _read_bytes(source)
    found = _salvage(data, name)
    messages: list[tuple[str, dict[str, Any]]] = []
    other: dict[str, str] = {}  # topic: encoding, of messages not in JSON (altl writes none)
    newer: str | None = None  # what the session message says of the altl that wrote the file
    for k, record in enumerate(found.messages, start=1):
        channel = found.channels[record.channel_id]
        if channel.message_encoding != "json":
            other.setdefault(channel.topic, channel.message_encoding)
            continue
        if channel.topic == "/altl/session" and newer is None:
            newer = written_by_newer(recorded_version(record.data))
        try:
            messages.append((channel.topic, parse_message(channel.topic, record.data)))
        except MalformedMessage as e:
            if newer:  # a later altl may write a message this one does not know the shape of
                raise SessionFileError(f"{name}: the file was {newer}, which cannot read its message {k} "
                                       f"({channel.topic}: {e}); upgrade altl to read it") from None
            raise SessionFileError(f"{name}: message {k} ({channel.topic}) is malformed: {e}") from None
    note = _note(found, len(found.messages), len(found.messages) - len(messages))
    if "/altl/session" in other:
        raise SessionFileError(f"{name}: its /altl/session message is in the encoding {other['/altl/session'][:40]!r}, "
                               f"not JSON, so it is not a session altl wrote (altl reads JSON messages only; {note})")
    if not any(topic == "/altl/session" for topic, _ in messages):
        raise SessionFileError(f"{name}: holds no /altl/session message, so it is not a readable session ({note})")
    recovered = [m.metadata for m in found.metadata if m.name == RECOVERED]
    damaged, lost = bool(found.damage), found.lost
    for marker in recovered:  # what the files it was recovered from had lost is lost here too
        damaged = damaged or marker.get("damaged") == "true"
        before = _counts(marker.get("lost", "{}"))
        lost = None if lost is None or before is None else \
            {topic: lost.get(topic, 0) + before.get(topic, 0) for topic in {*lost, *before}}
    if recovered:
        source_name, problem = recovered[0].get("source", "?")[:200], recovered[0].get("problem", "")[:600]
        whole = f"the file holds {len(found.messages)} message{'' if len(found.messages) == 1 else 's'}"
        note = (f"{whole if found.complete else note}{',' if found.complete else ';'} recovered (altl recover) "
                f"from {source_name}, which was read in part: {problem or 'cut off or damaged'}")
    stops = [m.metadata for m in found.metadata if m.name == STOPPED]
    stopped = (stops[0].get("why") or "by a signal")[:600] if stops else None
    by = "error" if stops and stops[0].get("by") == "error" else "signal"  # a record that does not say: older
    if stopped:
        note = f"{note}; the session was {'ended by an error' if by == 'error' else 'stopped'}: {stopped}"
    times = [m.log_time for m in found.messages]  # max - min: a file made elsewhere need not keep them in order
    seconds = (max(times) - min(times)) / 1e9
    return SessionRecord(name, messages, found.complete and not recovered, note, damaged, lost, seconds, stopped,
                         _declared(found), by, min(times) / 1e9 if times else 0.0)


def _declared(found: Salvage) -> dict[str, frozenset[str]]:
    """By topic, the top-level properties its channel's JSON schema declares (those of every channel
    of the topic, if a file has several); a schema that is not JSON Schema or not readable declares none."""
    declared: dict[str, frozenset[str]] = {}
    for channel in found.channels.values():
        schema = found.schemas.get(channel.schema_id)
        try:
            names = json.loads(schema.data)["properties"] if schema and schema.encoding == "jsonschema" else None
        except (ValueError, TypeError, KeyError, RecursionError):
            names = None
        if isinstance(names, dict):
            fields = frozenset(map(str, names))
            declared[channel.topic] = declared[channel.topic] & fields if channel.topic in declared else fields
    return declared


def _counts(text: str) -> dict[str, int] | None:
    """The ``lost`` counts a recovered file's marker holds (JSON; ``null``: not known)."""
    try:
        counts = json.loads(text)
    except ValueError:
        return None
    if not isinstance(counts, dict):
        return None
    return {str(k)[:200]: v for k, v in counts.items() if isinstance(v, int) and not isinstance(v, bool) and v > 0}


def _note(found: Salvage, n: int, not_json: int) -> str:
    """How the file ends, in one sentence: ``n`` messages read, ``not_json`` of them left out."""
    counted = f"{n} message{'' if n == 1 else 's'}" + (f" ({not_json} not in JSON, left out)" if not_json else "")
    if found.complete:
        return f"the file is complete: {counted}"
    if found.trailing and found.read_to_end and not found.damage and not found.unusable:
        return f"the file holds {counted}, but it goes on past its end: {found.problem}"
    if found.read_to_end:
        return f"the file is read to its end, {counted} in all, but it is damaged: {found.problem}"
    return f"the file ends after {counted}; {found.problem}"


def recover(broken: str | Path, fixed: str | Path) -> int:
    """Copy every readable message of ``broken`` into a new, finished MCAP file at ``fixed``.

    Schemas, channels, log and publish times, sequence numbers and metadata are kept. When
    ``broken`` was read in part (cut off or damaged) a metadata record ``altl_recovered`` says so
    (``source``: its file name, ``problem``: what was wrong, ``damaged``: ``true`` when records were
    passed over inside it, ``lost``: the messages lost by topic, in JSON, ``null`` when not known),
    and ``read_session`` reads the new file as not complete. Returns the number of messages copied.
    Raises ``SessionFileError`` if ``broken`` is empty or not MCAP, if ``fixed`` exists, or if it
    cannot be written (a full disk): then the part written is removed, so that a retry is not blocked.
    """
    found = _salvage(*_read_bytes(broken))
    stream = open_new(Path(fixed))
    done = False
    try:
        writer = writer_for(stream)
        writer.start(profile="", library=f"altl/{__version__} recover")
        for record in found.metadata:
            writer.add_metadata(record.name, record.metadata)
        if not found.complete:
            writer.add_metadata(RECOVERED, {"source": Path(broken).name, "problem": found.problem,
                                            "damaged": "true" if found.damage else "false",
                                            "lost": json.dumps(found.lost), "altl_version": __version__})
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
