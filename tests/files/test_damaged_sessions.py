"""Session files damaged inside (not only cut off): a flipped bit in a length field, random edits,
files recovered from damaged or cut-off ones, and messages in an encoding altl does not write.

Every file is recorded by ``altl evaluate --record``, damaged here byte by byte, and read back by
``altl replay``, ``export`` and ``recover`` and by mcap's own reader.
"""

from __future__ import annotations

import csv
import io
import json
import random
import re
from pathlib import Path

import pytest
from mcap.reader import make_reader
from mcap.writer import Writer
from typer.testing import CliRunner

from altl.cli.app import app

runner = CliRunner()
COMPARED = {"/altl/demonstration", "/altl/query", "/altl/answer", "/altl/update", "/altl/iteration"}


@pytest.fixture(scope="module")
def recorded(paper_session: Path) -> bytes:
    return paper_session.read_bytes()


def records(data: bytes) -> list[tuple[int, int, int]]:
    """``(opcode, start, end)`` of every top-level record, walked by the length fields (intact file)."""
    at, found = 8, []
    while at + 9 <= len(data) - 8:
        end = at + 9 + int.from_bytes(data[at + 1:at + 9], "little")
        found.append((data[at], at, end))
        at = end
    return found


def chunks(data: bytes) -> list[tuple[int, int]]:
    return [(start, end) for opcode, start, end in records(data) if opcode == 0x06]


def plain(data: bytes) -> list[str]:
    """The topics of the messages mcap's own reader gives (it finds chunks by the summary's index)."""
    return [channel.topic for _, channel, _ in make_reader(io.BytesIO(data)).iter_messages()]


def written(path: Path, data: bytes | bytearray) -> Path:
    path.write_bytes(bytes(data))
    return path


def test_a_flipped_bit_in_a_chunk_length_costs_one_message_and_replay_says_it_differs(recorded, tmp_path):
    data = bytearray(recorded)
    start, _ = chunks(recorded)[10]
    data[start + 3] ^= 0x01  # one bit of the 11th chunk's length field: the length now runs past the file
    broken = written(tmp_path / "onebit.mcap", data)
    everything = plain(recorded)
    assert plain(bytes(data)) == everything  # the plain reader finds every message by the chunk index

    replayed = runner.invoke(app, ["replay", str(broken)])
    assert replayed.exit_code == 1, replayed.output  # the lost /altl/iteration is a divergence, not a match
    assert "replay matches" not in replayed.output
    assert f"it is damaged: 1 damaged stretch passed over (the first: the record at byte {start}" in replayed.output
    assert "cut off" not in replayed.output
    assert f"the file is read to its end, {len(everything) - 1} messages in all" in replayed.output

    fixed = tmp_path / "fixed.mcap"
    result = runner.invoke(app, ["recover", str(broken), str(fixed)])
    assert result.exit_code == 0 and f"wrote {len(everything) - 1} messages" in result.output, result.output
    assert len(plain(fixed.read_bytes())) == len(everything) - 1
    again = runner.invoke(app, ["replay", str(fixed)])  # the loss is not made permanent: still a divergence
    assert again.exit_code == 1 and "recovered (altl recover) from onebit.mcap" in again.output, again.output


def test_a_length_that_swallows_the_next_chunk_loses_no_message(recorded, tmp_path):
    data = bytearray(recorded)
    layout = records(recorded)
    k = next(k for k, (opcode, _, _) in enumerate(layout) if opcode == 0x07 and k > 20)  # a message index
    _, start, _ = layout[k]
    swallowed = layout[k + 1][2] - layout[k + 1][1]  # the next chunk, whole: the length lands on a record
    length = int.from_bytes(data[start + 1:start + 9], "little") + swallowed
    data[start + 1:start + 9] = length.to_bytes(8, "little")
    broken = written(tmp_path / "long.mcap", data)
    assert plain(bytes(data)) == plain(recorded)
    result = runner.invoke(app, ["replay", str(broken)])
    assert result.exit_code == 0, result.output  # nothing is lost: the replay matches, and says the file is damaged
    assert f"the file is read to its end, {len(plain(recorded))} messages in all, but it is damaged" in result.output
    assert f"the record at byte {start}, its length field says {swallowed:,} bytes more" in result.output


@pytest.mark.parametrize("seed", range(12))
def test_random_edits_inside_a_file_never_drop_the_session_silently(recorded, tmp_path, seed):
    """One to three bytes flipped, inserted or deleted between the first chunk and the summary: each
    edit costs at most the record it hits, and replay exits 0 only if no compared message was lost."""
    rng = random.Random(seed)
    first, last = chunks(recorded)[0][1], chunks(recorded)[-1][1]
    data, edits = bytearray(recorded), rng.randint(1, 3)
    for _ in range(edits):
        at, how = rng.randrange(first, last), rng.choice("fid")
        if how == "f":
            data[at] ^= 1 << rng.randrange(8)
        elif how == "i":
            data[at:at] = bytes([rng.randrange(256)])
        else:
            del data[at]
    broken = written(tmp_path / "edited.mcap", data)
    fixed = tmp_path / "fixed.mcap"
    result = runner.invoke(app, ["recover", str(broken), str(fixed)])
    assert result.exit_code == 0, result.output
    kept = plain(fixed.read_bytes())
    assert len(kept) >= len(plain(recorded)) - edits, result.output
    lost = [topic for topic in set(plain(recorded)) if plain(recorded).count(topic) > kept.count(topic)]
    replayed = runner.invoke(app, ["replay", str(broken)])
    assert replayed.exit_code == (1 if COMPARED & set(lost) else 0), (lost, replayed.output)
    if len(kept) < len(plain(recorded)):
        assert "damaged" in replayed.output and "cut off" not in replayed.output


def test_a_file_wiped_from_the_middle_to_its_footer_is_damaged_not_a_match(recorded, tmp_path):
    data = bytearray(recorded)
    middle = chunks(recorded)[len(chunks(recorded)) // 3][0] + 100
    footer = len(recorded) - 8 - 29
    data[middle:footer] = bytes(footer - middle)  # the later chunks and the summary (its statistics) are zeros
    broken = written(tmp_path / "wiped.mcap", data)
    result = runner.invoke(app, ["replay", str(broken)])
    assert result.exit_code == 1, result.output
    assert "the file is damaged, and what it lost cannot be counted" in result.output
    assert "it is damaged" in result.output and "cut off" not in result.output


def export_rows(tmp_path: Path, *paths: Path) -> tuple[list[dict[str, str]], str]:
    table = tmp_path / "sessions.csv"
    table.unlink(missing_ok=True)
    result = runner.invoke(app, ["export", *map(str, paths), "--csv", str(table)])
    assert result.exit_code == 0, result.output
    with open(table, newline="") as f:
        return list(csv.DictReader(f)), result.output


@pytest.mark.parametrize("damage", ["killed", "flipped"])
def test_a_recovered_file_keeps_saying_it_was_read_in_part(recorded, tmp_path, damage):
    if damage == "killed":  # what SIGKILL leaves: every flushed chunk, no summary or footer
        data = bytearray(recorded[: chunks(recorded)[20][0]])
        words = "recovered (altl recover) from broken.mcap, which was read in part: it stops between two records"
    else:
        data = bytearray(recorded)  # the chunk of a table snapshot, which replay does not compare
        start, end = chunks(recorded)[plain(recorded).index("/altl/table", 20)]
        data[(start + end) // 2] ^= 0x01
        words = "recovered (altl recover) from broken.mcap, which was read in part: 1 damaged stretch passed over"
    broken, fixed = written(tmp_path / "broken.mcap", data), tmp_path / "fixed.mcap"
    (before,), _ = export_rows(tmp_path, broken)
    assert before["complete"] == "false"
    assert runner.invoke(app, ["recover", str(broken), str(fixed)]).exit_code == 0
    (after,), said = export_rows(tmp_path, fixed)
    assert after["complete"] == "false"
    assert "fixed.mcap: read only in part" in said and words in said.replace("\n", " "), said
    with open(fixed, "rb") as f:  # any reader sees it: a metadata record of its own
        names = [m.name for m in make_reader(f).iter_metadata()]
    assert names == ["altl", "altl_recovered"]
    whole = tmp_path / "whole.mcap"  # a finished file recovered is still a whole one
    assert runner.invoke(app, ["recover", str(written(tmp_path / "w.mcap", recorded)), str(whole)]).exit_code == 0
    (row,), _ = export_rows(tmp_path, whole)
    assert row["complete"] == "true"


def test_a_session_message_in_another_encoding_is_refused_as_such(tmp_path):
    buf = io.BytesIO()
    writer = Writer(buf)
    writer.start()
    schema = writer.register_schema("altl.Session", "protobuf", b"\x0a\x00")
    channel = writer.register_channel("/altl/session", "protobuf", schema)
    writer.add_message(channel, 1, b"\x08\x01", 1)
    writer.finish()
    path = written(tmp_path / "proto.mcap", buf.getvalue())
    result = runner.invoke(app, ["replay", str(path)])
    assert result.exit_code == 2
    line = result.output.strip()
    assert line.startswith(f"altl: error: {path}: its /altl/session message is in the encoding 'protobuf', not JSON")
    assert "1 message" in line and "0 messages" not in line and "\n" not in line


def test_export_leaving_out_a_damaged_file_says_it_is_damaged(recorded, tmp_path):
    data = bytearray(recorded)
    start, end = chunks(recorded)[10]
    data[(start + end) // 2] ^= 0xFF  # inside the compressed records: that chunk's message is lost
    broken = written(tmp_path / "inside.mcap", data)
    result = runner.invoke(app, ["export", str(broken), "--csv", str(tmp_path / "s.csv")], env={"COLUMNS": "300"})
    assert result.exit_code == 1, result.output
    said = " ".join(result.output.split())
    assert f"{broken}: left out:" in said and "damage" in said.split("left out:")[1], said


def test_a_chunk_written_twice_is_read_once_and_the_file_said_damaged(recorded, tmp_path):
    layout = records(recorded)
    k = next(k for k, (opcode, _, _) in enumerate(layout) if opcode == 0x06 and k > 20)
    j = k + 1
    while layout[j][0] == 0x07:  # the chunk's message indexes go with it
        j += 1
    start, end = layout[k][1], layout[j - 1][2]
    doubled = written(tmp_path / "doubled.mcap", recorded[:end] + recorded[start:end] + recorded[end:])
    replayed = runner.invoke(app, ["replay", str(doubled)], env={"COLUMNS": "300"})
    assert replayed.exit_code == 0, replayed.output  # nothing is lost: the replay matches
    said = " ".join(replayed.output.split())
    assert f"the file is read to its end, {len(plain(recorded))} messages in all, but it is damaged" in said
    assert "a message repeated" in said
    rows, _ = export_rows(tmp_path, doubled)
    assert [row["complete"] for row in rows] == ["false"]


def test_replay_json_counts_the_messages_that_matched_before_a_divergence(recorded, tmp_path):
    data = bytearray(recorded)
    start, end = chunks(recorded)[10]
    data[(start + end) // 2] ^= 0xFF
    broken = written(tmp_path / "inside.mcap", data)
    replayed = runner.invoke(app, ["replay", str(broken), "--json"])
    assert replayed.exit_code == 1
    check = json.loads(replayed.stdout)["replay"]
    first = int(re.match(r"message (\d+) ", check["divergence"])[1])
    assert check["matches"] is False and check["compared"] == first - 1 > 0


SANDWICH = Path(__file__).resolve().parents[2] / "sessions" / "paper-sandwich.mcap"


def _summary_records(data: bytes) -> dict[int, int]:
    """By opcode, where the first record of the summary section of a finished MCAP file starts (the
    footer, before the closing magic, gives the section's start)."""
    footer = len(data) - 8 - 29
    at, first = int.from_bytes(data[footer + 9:footer + 17], "little"), {}
    while at < footer:
        first.setdefault(data[at], at)
        at += 9 + int.from_bytes(data[at + 1:at + 9], "little")
    return first


@pytest.mark.parametrize(("record", "opcode"), [("a schema", 0x03), ("a chunk index", 0x08)])
def test_a_bit_flipped_in_the_summary_section_is_named_and_the_messages_still_read(tmp_path, record, opcode):
    data = bytearray(SANDWICH.read_bytes())
    start = _summary_records(bytes(data))
    at = start[opcode] + 9 + 12  # inside the record, past its opcode and length: it still reads
    data[at] ^= 0x04
    path = tmp_path / "summary.mcap"
    path.write_bytes(bytes(data))
    summary = min(start.values())
    result = runner.invoke(app, ["replay", str(path)])
    assert result.exit_code == 0, result.output  # every message is in the data section, whose chunks check
    said = " ".join(result.output.split())
    assert (f"its summary section (the index at the end, from byte {summary}) fails the footer's CRC, so the "
            "messages were read from the data section alone") in said, said
    assert "replay matches the record (60 messages compared)" in said
    exported = runner.invoke(app, ["export", str(path)])
    (row,) = csv.DictReader(io.StringIO(exported.stdout))
    assert row["complete"] == "false"
