"""A finished file's summary: its statistics tell what a file lacks, and damage to it costs no message."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from altl.files.sessionfile import read_session

MAGIC_BYTES = 8
CHUNK, MESSAGE_INDEX, DATA_END, STATISTICS = 0x06, 0x07, 0x0F, 0x0B


def _records(data: bytes) -> list[tuple[int, int, int]]:
    """(opcode, start, end) of every record of a finished MCAP file, walked by their length fields."""
    out, at = [], MAGIC_BYTES
    while at + 9 <= len(data) - MAGIC_BYTES:
        opcode, length = data[at], int.from_bytes(data[at + 1:at + 9], "little")
        out.append((opcode, at, at + 9 + length))
        at += 9 + length
    return out


def _recorded(tmp_path: Path) -> Path:
    folder = tmp_path / "rec"
    subprocess.run([sys.executable, "-m", "altl", "evaluate", "sandwich", "--trials", "1", "--record", str(folder)],
                   check=True, capture_output=True, stdin=subprocess.DEVNULL)
    [path] = folder.glob("*.mcap")
    return path


def test_a_chunk_removed_whole_is_named_from_the_statistics_though_nothing_is_damaged(tmp_path):
    path = _recorded(tmp_path)
    data = path.read_bytes()
    records = _records(data)
    chunks = [k for k, (op, _, _) in enumerate(records) if op == CHUNK]
    k = chunks[len(chunks) // 2]  # one from the middle, with the message indexes that follow it
    start, end = records[k][1], records[k][2]
    while records[k + 1][0] == MESSAGE_INDEX:
        k += 1
        end = records[k][2]
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[:start] + data[end:])
    record = read_session(cut)
    assert not record.complete
    assert "that the file's statistics count" in record.end_note and "records were removed from it" in record.end_note
    assert read_session(path).complete  # the file as written


def test_damage_to_the_summary_alone_loses_no_message_and_the_replay_matches(tmp_path):
    path = _recorded(tmp_path)
    data = bytearray(path.read_bytes())
    records = _records(bytes(data))
    after = next(e for op, _, e in records if op == DATA_END)
    _, start, _ = next(r for r in records if r[0] == STATISTICS and r[1] >= after)
    data[start + 2] ^= 0x7F  # its length field: the record cannot be read where it lies
    damaged = tmp_path / "damaged.mcap"
    damaged.write_bytes(bytes(data))
    record = read_session(damaged)
    assert not record.complete and "summary section" in record.end_note
    assert len(record.messages) == len(read_session(path).messages)
    replayed = subprocess.run([sys.executable, "-m", "altl", "replay", str(damaged)], capture_output=True, text=True,
                              stdin=subprocess.DEVNULL)
    assert replayed.returncode == 0 and "replay matches the record" in replayed.stderr, replayed.stderr
