"""MCAP session files (design §5): write events as they happen, read them back, salvage cut-off files.

Every message is JSON on the channel of its topic; each channel carries the JSON Schema generated
from the topic's dataclass in ``altl.files.messages``. The recorder flushes after every message, which
writes it as a chunk of its own (zstd), so a process killed at any point leaves every message it
emitted readable: mcap's default keeps a 1 MiB chunk in memory, and a crash then leaves an empty file.
The reader reads records in file order and stops at the first one that is cut off or corrupt.
"""

from __future__ import annotations

import io
import json
import re
import struct
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import asdict, dataclass
from datetime import datetime
from pathlib import Path
from typing import IO, Any, BinaryIO

from mcap.decoder import DecoderFactory
from mcap.exceptions import McapError
from mcap.records import Channel, Message, Metadata, Schema
from mcap.stream_reader import StreamReader
from mcap.writer import CompressionType, Writer
from pydantic import TypeAdapter
from pydantic.json_schema import GenerateJsonSchema
from zstandard import ZstdError

from altl.core.version import __version__
from altl.errors import SessionFileError
from altl.files.messages import SCHEMA_NAMES, TOPICS

MAGIC = b"\x89MCAP0\r\n"
Emit = Callable[[str, Any], None]
# What a cut-off or corrupt record can raise inside mcap's stream reader: its own errors, short reads
# in struct.unpack, bad UTF-8 in a cut string, failed chunk decompression (zstd/lz4 raise these).
_UNREADABLE = (McapError, struct.error, ValueError, EOFError, RuntimeError, MemoryError, OverflowError,
               ZstdError)


class _AllFieldsRequired(GenerateJsonSchema):
    """Marks every field required: messages always carry their full shape, defaults included."""

    def field_is_required(self, field: Any, total: bool) -> bool:
        return True


def schema_for(message_type: type) -> dict[str, Any]:
    """The JSON Schema of a message dataclass, generated from its fields and self-contained.

    ``$ref``s are inlined and every object gets a ``properties`` key (the open-source Foxglove
    Studio's JSON Schema parser follows neither ``$defs`` nor objects without ``properties``).
    """
    raw = TypeAdapter(message_type).json_schema(mode="serialization", schema_generator=_AllFieldsRequired)
    defs = raw.pop("$defs", {})

    def inline(node: Any, seen: tuple[str, ...]) -> Any:
        if isinstance(node, list):
            return [inline(item, seen) for item in node]
        if not isinstance(node, dict):
            return node
        node = dict(node)
        if "$ref" in node:
            name = node.pop("$ref").rsplit("/", 1)[-1]
            if name in seen:
                raise TypeError(f"{message_type.__name__}: recursive type {name} cannot be inlined")
            node = {**inline(defs[name], (*seen, name)), **node}
        out = {key: inline(value, seen) for key, value in node.items()}
        if out.get("type") == "object":
            out.setdefault("properties", {})
        return out

    return {"$schema": "https://json-schema.org/draft/2020-12/schema", **inline(raw, ())}


class JsonDecoderFactory(DecoderFactory):
    """Decodes ``json`` channels for mcap's ``iter_decoded_messages`` (mcap ships no JSON decoder)."""

    def decoder_for(self, message_encoding: str, schema: Schema | None) -> Callable[[bytes], Any] | None:
        return json.loads if message_encoding == "json" else None


def _os_error(what: object, doing: str, e: OSError) -> SessionFileError:
    return SessionFileError(f"{what}: cannot {doing} ({e.strerror or e})")


def _open_new(path: Path) -> BinaryIO:
    try:
        return open(path, "xb")  # noqa: SIM115 - the caller owns and closes it
    except FileExistsError:
        raise SessionFileError(f"{path}: already exists; altl never overwrites a session file") from None
    except OSError as e:
        raise _os_error(path, "create the file", e) from None


def _writer(stream: IO[bytes]) -> Writer:
    # Measured on recorded sessions: one zstd chunk per message makes files 2.8x smaller than no
    # chunking (the table messages are repetitive JSON) and keeps them indexed for Foxglove.
    return Writer(stream, compression=CompressionType.ZSTD)


class Recorder:
    """Writes one session to an MCAP file as its events happen.

    Args:
        output: a path (a new file; an existing one is refused) or a seekable binary stream, which
            the recorder writes to but does not close.
        clock: log time source in ns since the epoch (default ``time.time_ns``); log times are made
            strictly increasing, so a clock that repeats still gives every message its own time.
    """

    def __init__(self, output: str | Path | BinaryIO, *, clock: Callable[[], int] | None = None) -> None:
        self._owns_stream = isinstance(output, (str, Path))
        self.name = str(output) if self._owns_stream else getattr(output, "name", "<stream>")
        self._stream: IO[bytes] = _open_new(Path(output)) if self._owns_stream else output  # type: ignore[arg-type]
        self._clock = clock or time.time_ns
        self._last_ns, self._count, self._closed = -1, 0, False
        self._writer = _writer(self._stream)
        self._channels: dict[str, int] = {}
        try:
            self._guard(self._start)
        except SessionFileError:
            if self._owns_stream:
                self._stream.close()
            raise

    def _start(self) -> None:
        self._writer.start(profile="", library=f"altl/{__version__}")
        self._writer.add_metadata("altl", {"altl_version": __version__})
        for topic, message_type in TOPICS.items():
            data = json.dumps(schema_for(message_type)).encode()
            schema_id = self._writer.register_schema(SCHEMA_NAMES[topic], "jsonschema", data)
            self._channels[topic] = self._writer.register_channel(topic, "json", schema_id)
        self._writer.flush()

    def _guard(self, action: Callable[[], None]) -> None:
        try:
            action()
        except OSError as e:
            raise _os_error(self.name, "write the session file", e) from None

    def emit(self, topic: str, message: Any) -> None:
        """Write ``message`` (the dataclass of ``topic`` in ``TOPICS``) and flush it to the file."""
        if self._closed:
            raise ValueError(f"{self.name}: the recorder is closed")
        if type(message) is not TOPICS.get(topic):
            raise TypeError(f"{topic!r} does not carry {type(message).__name__} (see altl.files.messages.TOPICS)")
        data = json.dumps(asdict(message)).encode()
        log_ns = max(self._clock(), self._last_ns + 1)

        def write() -> None:
            self._writer.add_message(self._channels[topic], log_ns, data, log_ns, sequence=self._count)
            self._writer.flush()  # writes the message as a chunk of its own: nothing waits in memory

        self._guard(write)
        self._last_ns, self._count = log_ns, self._count + 1

    def close(self) -> None:
        """Finish the file (summary, footer, magic); calling it again does nothing."""
        if self._closed:
            return
        self._closed = True
        try:
            self._guard(self._writer.finish)
            self._guard(self._stream.flush)
        finally:
            if self._owns_stream:
                self._stream.close()


@contextmanager
def recorded_session(path: str | Path) -> Iterator[Emit]:
    """Record to a new file at ``path``; the file is finished however the block ends (Ctrl-C too).

    Raises:
        SessionFileError: ``path`` exists or cannot be created.
    """
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise _os_error(path.parent, "create the directory", e) from None
    recorder = Recorder(path)
    try:
        yield recorder.emit
    finally:
        recorder.close()


def default_session_path(task_name: str, directory: str | Path = "sessions", *,
                         now: datetime | None = None) -> Path:
    """``<directory>/<YYYYmmdd-HHMMSS>-<task>.mcap``, with ``-2``, ``-3``… added if that file exists."""
    safe = re.sub(r"[^A-Za-z0-9._-]+", "-", task_name).strip("-.") or "session"
    stem = f"{(now or datetime.now()).strftime('%Y%m%d-%H%M%S')}-{safe}"
    candidate, n = Path(directory) / f"{stem}.mcap", 1
    while candidate.exists():
        n += 1
        candidate = Path(directory) / f"{stem}-{n}.mcap"
    return candidate


@dataclass(frozen=True)
class _Salvage:
    """Every complete record of an MCAP file, in file order, and how the file ends."""

    schemas: dict[int, Schema]
    channels: dict[int, Channel]
    messages: list[Message]
    metadata: list[Metadata]
    complete: bool
    problem: str  # "" when complete


def _salvage(data: bytes, name: str) -> _Salvage:
    if not data:
        raise SessionFileError(f"{name}: the file is empty (0 bytes); it is not a session file")
    if not data.startswith(MAGIC):
        raise SessionFileError(f"{name}: not an MCAP file (it does not start with the MCAP magic bytes)")
    stream = io.BytesIO(data)
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    messages: list[Message] = []
    metadata: list[Metadata] = []
    end = len(MAGIC)  # offset just past the last complete record
    try:
        # A record longer than the whole file is cut off or corrupt: don't allocate for it. The
        # reader stops by itself after the footer and the closing magic.
        for record in StreamReader(stream, validate_crcs=True, record_size_limit=len(data)).records:
            if isinstance(record, Schema):
                schemas.setdefault(record.id, record)  # the summary section repeats them
            elif isinstance(record, Channel):
                if record.schema_id and record.schema_id not in schemas:
                    raise McapError(f"channel {record.id} names unknown schema {record.schema_id}")
                channels.setdefault(record.id, record)
            elif isinstance(record, Message):
                if record.channel_id not in channels:
                    raise McapError(f"message on unknown channel {record.channel_id}")
                messages.append(record)
            elif isinstance(record, Metadata):
                metadata.append(record)
            end = stream.tell()
    except _UNREADABLE as e:
        if stream.tell() < len(data):
            problem = f"the record at byte {end} is corrupt ({type(e).__name__}: {e})"
        elif end == len(data):
            problem = "it stops between two records, without the MCAP footer (written by a process that did not finish)"
        else:
            problem = (f"it was cut off in the middle of a record at byte {end} "
                       "(written by a process that did not finish)")
        return _Salvage(schemas, channels, messages, metadata, False, problem)
    return _Salvage(schemas, channels, messages, metadata, True, "")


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


def _read_bytes(source: str | Path | BinaryIO) -> tuple[bytes, str]:
    if isinstance(source, (str, Path)):
        try:
            return Path(source).read_bytes(), str(source)
        except OSError as e:
            raise _os_error(source, "read the file", e) from None
    return source.read(), getattr(source, "name", "<stream>")


def read_session(source: str | Path | BinaryIO) -> SessionRecord:
    """Read a session file, finished or cut off, keeping every complete message in file order.

    Raises:
        SessionFileError: the file is empty, not MCAP, or holds no ``/altl/session`` message.
    """
    data, name = _read_bytes(source)
    found = _salvage(data, name)
    messages: list[tuple[str, dict[str, Any]]] = []
    problem = found.problem
    for record in found.messages:
        channel = found.channels[record.channel_id]
        if channel.message_encoding != "json":
            continue
        try:
            messages.append((channel.topic, json.loads(record.data)))
        except ValueError:
            problem = f"message {len(messages) + 1} ({channel.topic}) is not valid JSON; reading stopped there"
            break
    n, s = len(messages), "" if len(messages) == 1 else "s"
    note = f"the file ends after {n} message{s}; {problem}" if problem else f"the file is complete: {n} message{s}"
    if not any(topic == "/altl/session" for topic, _ in messages):
        raise SessionFileError(f"{name}: holds no /altl/session message, so it is not a readable session ({note})")
    return SessionRecord(name, messages, found.complete and not problem, note)


def recover(broken: str | Path, fixed: str | Path) -> int:
    """Copy every complete message of ``broken`` into a new, finished MCAP file at ``fixed``.

    Schemas, channels, log and publish times, sequence numbers and metadata are kept. Returns the
    number of messages copied. Raises ``SessionFileError`` if ``broken`` is empty or not MCAP, or
    if ``fixed`` exists.
    """
    found = _salvage(*_read_bytes(broken))
    stream = _open_new(Path(fixed))
    try:
        writer = _writer(stream)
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
    except OSError as e:
        raise _os_error(fixed, "write the recovered file", e) from None
    finally:
        stream.close()
    return len(found.messages)
