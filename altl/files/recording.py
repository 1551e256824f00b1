"""Writing MCAP session files as a session happens.

Every message is JSON on the channel of its topic; each channel carries the JSON Schema generated
from the topic's dataclass in ``altl.files.messages``. The recorder flushes after every message, which
writes it as a chunk of its own (zstd), so a process killed at any point leaves every message it
emitted readable: mcap's default keeps a 1 MiB chunk in memory, and a crash then leaves an empty file.
Reading, salvaging and recovering such files is ``altl.files.sessionfile``.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import re
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from datetime import datetime
from pathlib import Path
from typing import IO, Any, BinaryIO

from mcap.writer import CompressionType, Writer

from altl.core.stops import stop_reason
from altl.core.version import __version__
from altl.errors import SessionFileError, SessionFileExists
from altl.files.foxglove import stamped
from altl.files.message_schema import schema_for
from altl.files.messages import SCHEMA_NAMES, TOPICS, SceneUpdateMsg, to_json

Emit = Callable[[str, Any], None]
# The metadata record of a session stopped by a signal (Ctrl-C, SIGTERM, SIGHUP), written as the file
# is finished: ``why`` says which. Not a message: nothing the learner or the teacher did.
STOPPED = "altl_stopped"


def os_error(what: object, doing: str, e: OSError) -> SessionFileError:
    return SessionFileError(f"{what}: cannot {doing} ({e.strerror or e})")


def open_new(path: Path) -> BinaryIO:
    try:
        return open(path, "xb")  # noqa: SIM115 - the caller owns and closes it
    except FileExistsError:
        raise SessionFileExists(str(path)) from None
    except OSError as e:
        raise os_error(path, "create the file", e) from None


def writer_for(stream: IO[bytes]) -> Writer:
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
        self._stream: IO[bytes]
        if isinstance(output, (str, Path)):
            self.name, self._stream = str(output), open_new(Path(output))
        else:
            self.name, self._stream = getattr(output, "name", "<stream>"), output
        self._clock = clock or time.time_ns
        self._last_ns, self._count, self._closed = -1, 0, False
        self._writer = writer_for(self._stream)
        self._channels: dict[str, int] = {}
        try:
            self._guard(self._start)
        except BaseException:  # a full disk, or Ctrl-C while the header is written: no session in it
            self._closed = True
            if self._owns_stream:
                discard(self._stream, Path(self.name))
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
            raise os_error(self.name, "write the session file", e) from None

    def emit(self, topic: str, message: Any) -> None:
        """Write ``message`` (the dataclass of ``topic`` in ``TOPICS``) and flush it to the file."""
        if self._closed:
            raise ValueError(f"{self.name}: the recorder is closed")
        if type(message) is not TOPICS.get(topic):
            raise TypeError(f"{topic!r} does not carry {type(message).__name__} (see altl.files.messages.TOPICS)")
        log_ns = max(self._clock(), self._last_ns + 1)
        if isinstance(message, SceneUpdateMsg):  # Foxglove places entities in time by their stamp
            message = stamped(message, log_ns)
        data = json.dumps(to_json(message)).encode()  # None fields left out

        def write() -> None:
            self._writer.add_message(self._channels[topic], log_ns, data, log_ns, sequence=self._count)
            self._writer.flush()  # writes the message as a chunk of its own: nothing waits in memory

        self._guard(write)
        self._last_ns, self._count = log_ns, self._count + 1

    @property
    def messages(self) -> int:
        """How many messages were written."""
        return self._count

    def abandon(self) -> None:
        """Close and remove a file of our own that no message was written to: it holds no session."""
        if self._owns_stream and self._count == 0 and not self._closed:
            self._closed = True
            discard(self._stream, Path(self.name))
        else:
            self.close(quiet=True)

    def close(self, *, quiet: bool = False, stopped: str | None = None, by: str = "signal") -> None:
        """Finish the file (summary, footer, magic); calling it again does nothing.

        Args:
            quiet: ignore a failure to finish (used while another error is already on its way:
                that one is reported, and every message flushed before it stays readable).
            stopped: the session was stopped by a signal (``by``: ``signal``) or ended by an error
                (``by``: ``error``), in words: recorded as the metadata record ``STOPPED``.

        Raises:
            SessionFileError: the file could not be finished (a full disk, a file-size limit).
        """
        if self._closed:
            return
        self._closed = True
        try:
            if stopped is not None:
                self._guard(lambda: self._writer.add_metadata(STOPPED, {"why": stopped, "by": by}))
            self._guard(self._writer.finish)
            self._guard(self._stream.flush)
        except SessionFileError:
            if not quiet:
                raise
        finally:
            if self._owns_stream:
                try:  # closing flushes what is still buffered, and can fail as writing does
                    self._guard(self._stream.close)
                except SessionFileError:
                    if not quiet:
                        raise


@contextmanager
def recorded_session(path: str | Path) -> Iterator[Emit]:
    """Record to a new file at ``path``; the file is finished however the block ends: a stop by a
    signal (Ctrl-C too) and an error that ended the session are recorded, ``STOPPED``.

    Raises:
        SessionFileError: ``path`` exists or cannot be created.
    """
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise os_error(path.parent, "create the directory", e) from None
    recorder = Recorder(path)
    try:
        yield recorder.emit
    except SessionFileError:
        recorder.abandon()  # writing failed: that first failure is the one to report
        raise
    except BaseException as e:
        if recorder.messages == 0:
            recorder.abandon()  # stopped before the session began: no file is left that holds none
        elif stop_reason(e) is not None:
            recorder.close(stopped=stop_reason(e))
        else:  # a teacher that raised (SystemExit too), a plug-in's mistake: the record does not end for the teacher
            recorder.close(stopped=f"{type(e).__name__}: {e}"[:600], by="error")
        raise
    recorder.close()


def discard(stream: IO[bytes], path: Path) -> None:
    """Close and remove a half-written file that this process created (errors of both ignored: the
    error being raised is the one to report)."""
    with contextlib.suppress(OSError):
        stream.close()
    with contextlib.suppress(OSError):
        path.unlink()


# The most bytes (UTF-8) of the part of a file name that a name gives: with the rest of the name (a
# time, or the settings of a run, at most about 100 bytes) it stays within the 255 bytes of a file name.
STEM_BYTES = 120
_DIGEST = 10  # hex digits of the hash that keeps two shortened stems apart


def file_stem(name: str) -> str:
    """``name`` (a task's, which may be any text) as part of a file name on any system: each run of
    characters but letters (of any script: ``三明治``, ``ödd``), digits, ``.``, ``_`` and ``-`` becomes one ``-``.
    A stem longer than ``STEM_BYTES`` keeps its start and ends in ``-`` and a hash of the whole stem, so
    that it is as deterministic, and as distinct from others, as the whole."""
    stem = re.sub(r"[^\w.-]+", "-", name).strip("-.") or "session"
    data = stem.encode()
    if len(data) <= STEM_BYTES:
        return stem
    start = data[: STEM_BYTES - _DIGEST - 1].decode(errors="ignore")  # a character cut in two is dropped
    return f"{start.rstrip('-.')}-{hashlib.sha256(data).hexdigest()[:_DIGEST]}"


def default_session_path(task_name: str, directory: str | Path = "sessions", *,
                         now: datetime | None = None) -> Path:
    """``<directory>/<YYYYmmdd-HHMMSS>-<task>.mcap``, with ``-2``, ``-3``… added if that file exists."""
    stem = f"{(now or datetime.now()).strftime('%Y%m%d-%H%M%S')}-{file_stem(task_name)}"
    candidate, n = Path(directory) / f"{stem}.mcap", 1
    while candidate.exists():
        n += 1
        candidate = Path(directory) / f"{stem}-{n}.mcap"
    return candidate
