"""One record of an MCAP file read at a byte offset, strictly within its length field, and whether a
whole record parses at an offset: what the salvage (``altl.files.salvage``) reads a file with, record
by record, and finds the next readable record with after damage. Where another MCAP file starts
(``cat cut.mcap other.mcap``), and whether a file ends as a finished one does.
"""

from __future__ import annotations

import io
import re
import struct

from mcap import records as mr
from mcap.data_stream import ReadDataStream
from mcap.exceptions import McapError
from mcap.opcode import Opcode
from mcap.records import Channel, Chunk, Footer, Header, McapRecord, Message, Metadata, Schema, Statistics
from mcap.stream_reader import breakup_chunk
from zstandard import ZstdError

from altl.files.salvage_notes import MAGIC

# What a corrupt record can raise inside mcap's record readers: its own errors, short reads in
# struct.unpack, bad UTF-8 in a string, failed chunk decompression (zstd/lz4 raise these).
UNREADABLE = (McapError, struct.error, ValueError, EOFError, RuntimeError, MemoryError, OverflowError,
              ZstdError)
_READERS = {Opcode.ATTACHMENT: mr.Attachment.read, Opcode.ATTACHMENT_INDEX: mr.AttachmentIndex.read,
            Opcode.CHANNEL: Channel.read, Opcode.CHUNK: Chunk.read, Opcode.CHUNK_INDEX: mr.ChunkIndex.read,
            Opcode.DATA_END: mr.DataEnd.read, Opcode.FOOTER: Footer.read, Opcode.HEADER: Header.read,
            Opcode.MESSAGE_INDEX: mr.MessageIndex.read, Opcode.METADATA: Metadata.read,
            Opcode.METADATA_INDEX: mr.MetadataIndex.read, Opcode.SCHEMA: Schema.read,
            Opcode.STATISTICS: Statistics.read, Opcode.SUMMARY_OFFSET: mr.SummaryOffset.read}
# Where a record may start: a known opcode (the header only opens a file) with a length under 4 GiB.
_START = re.compile(rb"(?=[\x02-\x0f][\x00-\xff]{4}\x00{4})", re.DOTALL)

_FOOTER_BYTES = 9 + 20  # opcode, length, summary start, summary offset start, summary CRC


class BadRecord(Exception):
    """A record that cannot be one: the reason in words."""


def record_at(data: bytes, at: int) -> tuple[McapRecord | None, int, int]:
    """The record starting at ``at``, where its content ends, and where its length field ends it."""
    if at + 9 > len(data):
        raise BadRecord("cut")
    opcode, length = data[at], int.from_bytes(data[at + 1:at + 9], "little")
    end = at + 9 + length
    if end > len(data):
        raise BadRecord(f"its length field says {length:,} bytes, more than the {len(data) - at - 9:,} left in "
                        "the file")
    body = ReadDataStream(io.BytesIO(data[at + 9:end]))
    if opcode == Opcode.MESSAGE:
        record: McapRecord | None = Message.read(body, length)
    elif opcode in _READERS:
        record = _READERS[Opcode(opcode)](body)
    elif opcode >= 0x80:  # a private record, which MCAP lets a reader pass over
        record = None
    else:
        raise BadRecord(f"opcode {opcode:#04x} is no MCAP record")
    return record, at + 9 + body.count, end


def parses(data: bytes, at: int) -> bool:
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
        record, _, _ = record_at(data, at)
        if isinstance(record, Chunk):
            breakup_chunk(record, validate_crc=True)
    except (BadRecord, *UNREADABLE):
        return False
    return True


def resume_at(data: bytes, at: int) -> int | None:
    """Where to read on after the unreadable record at ``at``: after it by its length field when a
    record parses there, else the next place forward where one does; ``None`` if none does."""
    if at + 9 <= len(data):
        after = at + 9 + int.from_bytes(data[at + 1:at + 9], "little")
        if after <= len(data) - len(MAGIC) and parses(data, after):
            return after
    for match in _START.finditer(data, at + 1):
        if parses(data, match.start()):
            return match.start()
    return None


def finished(data: bytes) -> bool:
    """Whether the file ends as a finished MCAP file does: a footer record, then the magic."""
    at = len(data) - len(MAGIC) - _FOOTER_BYTES
    return (at >= len(MAGIC) and data.endswith(MAGIC) and data[at] == Opcode.FOOTER
            and data[at + 1:at + 9] == (20).to_bytes(8, "little"))


def joined_at(data: bytes, at: int) -> bool:
    """Whether another MCAP file starts at ``at``: its magic, then a header record that reads."""
    if not data.startswith(MAGIC, at) or data[at + len(MAGIC):at + len(MAGIC) + 1] != bytes([Opcode.HEADER]):
        return False
    try:
        return isinstance(record_at(data, at + len(MAGIC))[0], Header)
    except (BadRecord, *UNREADABLE):
        return False


def next_joined(data: bytes, start: int, end: int) -> int | None:
    """Where the first file appended after ``start`` begins, if it begins before ``end``."""
    at = data.find(MAGIC, start, end + len(MAGIC))
    while at >= 0 and not joined_at(data, at):
        at = data.find(MAGIC, at + 1, end + len(MAGIC))
    return None if at < 0 else at
