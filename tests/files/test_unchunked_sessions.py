"""Session files written without chunks (another writer: mcap's ``Writer(use_chunking=False)``), with one
byte of one message's data flipped: no chunk's CRC tells the damage there, so a message that no longer
decodes is damage, as a damaged chunk is in a file altl wrote. It is passed over and counted lost, by
``replay``, ``export`` and ``recover`` alike; a malformed ``/altl/session`` message, and a malformed message
in a chunk whose CRC checks (a bad write, not damage), are still refused.

Every file is recorded by ``altl evaluate --record``, rewritten with the mcap package, damaged byte by
byte, and read back through the command line and by mcap's own reader.
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import pytest
from mcap.reader import make_reader
from mcap.writer import CompressionType, Writer
from typer.testing import CliRunner

from altl.cli.app import app
from altl.files.sessionfile import read_session

runner = CliRunner()
MESSAGE_OPCODE = 0x05
DATA_AT = 9 + 2 + 4 + 8 + 8  # a message record's data: after opcode, length, channel, sequence and two times


@pytest.fixture
def recorded(paper_session: Path) -> Path:
    return paper_session


def rewritten(source: Path, target: Path, *, chunked: bool = False, edit: tuple[int, bytes] | None = None,
              **options: object) -> Path:
    """``source`` written again by mcap's own writer, without chunks unless ``chunked`` (then with the CRCs
    it computes unless ``options`` say otherwise), ``edit``: the data of the message of that index replaced."""
    with source.open("rb") as f, target.open("wb") as g:
        reader, writer = make_reader(f), Writer(g, use_chunking=chunked, **options)
        writer.start()
        summary = reader.get_summary()
        schemas = {k: writer.register_schema(s.name, s.encoding, s.data) for k, s in summary.schemas.items()}
        channels = {k: writer.register_channel(c.topic, c.message_encoding, schemas.get(c.schema_id, 0), c.metadata)
                    for k, c in summary.channels.items()}
        for record in reader.iter_metadata():
            writer.add_metadata(record.name, record.metadata)
        for k, (_, channel, message) in enumerate(reader.iter_messages()):
            data = edit[1] if edit and edit[0] == k else message.data
            writer.add_message(channels[channel.id], message.log_time, data, message.publish_time, message.sequence)
        writer.finish()
    return target


def topics(path: Path) -> list[str]:
    with path.open("rb") as f:
        return [channel.topic for _, channel, _ in make_reader(f).iter_messages()]


def message_records(data: bytes) -> list[tuple[int, int]]:
    """``(start, end)`` of every top-level message record, walked by the length fields (intact file)."""
    at, found = 8, []
    while at + 9 <= len(data) - 8:
        end = at + 9 + int.from_bytes(data[at + 1:at + 9], "little")
        if data[at] == MESSAGE_OPCODE:
            found.append((at, end))
        at = end
    return found


def flipped(unchunked: Path, target: Path, topic: str, nth: int = 0) -> tuple[Path, int, int, bytes]:
    """``unchunked`` with the first byte of the data of its ``nth`` message on ``topic`` flipped (its ``{``,
    so that the JSON does not parse): the file, the message's index, its record's byte offset, its new data."""
    index = [k for k, t in enumerate(topics(unchunked)) if t == topic][nth]
    data = bytearray(unchunked.read_bytes())
    start, end = message_records(bytes(data))[index]
    data[start + DATA_AT] ^= 0x01
    target.write_bytes(bytes(data))
    return target, index, start, bytes(data[start + DATA_AT:end])


def said(result) -> str:
    return " ".join(result.output.split())


@pytest.fixture
def unchunked(recorded, tmp_path) -> Path:
    path = rewritten(recorded, tmp_path / "unchunked.mcap")
    assert message_records(path.read_bytes()), "the rewritten file holds its messages outside chunks"
    return path


def test_the_undamaged_unchunked_file_replays_whole(unchunked):
    result = runner.invoke(app, ["replay", str(unchunked)])
    assert result.exit_code == 0, result.output
    assert "note:" not in result.output and "matches the record" in result.output


def test_a_table_message_flipped_costs_that_message_for_replay_export_and_recover(unchunked, tmp_path):
    # it was "message 5 (/altl/table) is malformed: not valid JSON", the whole file refused by all three
    broken, index, offset, bad = flipped(unchunked, tmp_path / "broken.mcap", "/altl/table", 2)
    note = (f"1 message outside any CRC-checked chunk passed over as damaged (the first: the record at byte "
            f"{offset}, a /altl/table message that does not decode: not valid JSON")
    replayed = runner.invoke(app, ["replay", str(broken)], env={"COLUMNS": "200"})
    assert replayed.exit_code == 0, replayed.output  # a table snapshot is not compared
    assert note in said(replayed) and "1 message lost (1 /altl/table)" in said(replayed)
    assert "replay matches the record" in said(replayed)

    table = tmp_path / "rows.csv"
    exported = runner.invoke(app, ["export", str(broken), "--csv", str(table)], env={"COLUMNS": "300"})
    assert exported.exit_code == 0, exported.output
    assert f"{broken}: read only in part" in said(exported) and note in said(exported)
    with table.open(newline="") as f:
        (row,) = list(csv.DictReader(f))
    assert row["complete"] == "false" and row["converged"] == "true"

    fixed = tmp_path / "fixed.mcap"
    recovered = runner.invoke(app, ["recover", str(broken), str(fixed)])
    assert recovered.exit_code == 0, recovered.output
    before = topics(unchunked)
    expected = before[:index] + before[index + 1:]
    assert topics(fixed) == expected  # every message but the damaged one, in order
    with fixed.open("rb") as f:
        kept = [message.data for _, _, message in make_reader(f).iter_messages()]
        markers = {m.name: m.metadata for m in make_reader(io.BytesIO(fixed.read_bytes())).iter_metadata()}
    assert bad not in kept  # the bad bytes are not copied
    assert markers["altl_recovered"]["damaged"] == "true"
    assert json.loads(markers["altl_recovered"]["lost"]) == {"/altl/table": 1}
    again = runner.invoke(app, ["replay", str(fixed)], env={"COLUMNS": "200"})
    assert again.exit_code == 0, again.output
    assert "recovered (altl recover) from broken.mcap, which was read in part" in said(again)


def test_an_answer_flipped_is_lost_and_replay_stops_at_it(unchunked, tmp_path):
    broken, _, offset, _ = flipped(unchunked, tmp_path / "broken.mcap", "/altl/answer", 3)
    result = runner.invoke(app, ["replay", str(broken)], env={"COLUMNS": "200"})
    assert result.exit_code == 1, result.output
    words = said(result)
    # the next recorded answer is offered to the question the lost one answered: the replay stops there
    assert "altl: error:" in words and "answer 4: the record answers a label query, the learner asked a " \
        "location query" in words, words
    assert f"the record at byte {offset}, a /altl/answer message that does not decode" in words
    assert "1 message lost (1 /altl/answer)" in words


def test_a_cut_off_unchunked_file_counts_the_messages_it_passed_over(unchunked, tmp_path):
    # without the summary's statistics the damage is still counted: the message passed over is known
    damaged, _, offset, _ = flipped(unchunked, tmp_path / "damaged.mcap", "/altl/table", 1)
    data = damaged.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[:message_records(data)[40][0]])  # what a killed writer leaves: no summary, no footer
    record = read_session(cut)
    assert not record.complete and record.damaged
    assert record.lost == {"/altl/table": 1}
    assert f"at byte {offset}" in record.end_note and "stops between two records" in record.end_note


def test_a_malformed_session_message_is_still_refused(unchunked, tmp_path):
    broken, _, _, _ = flipped(unchunked, tmp_path / "broken.mcap", "/altl/session")
    for args in (["replay", str(broken)], ["recover", str(broken), str(tmp_path / "fixed.mcap")]):
        result = runner.invoke(app, args)
        assert result.exit_code == 2, result.output
        assert "message 1 (/altl/session) is malformed: not valid JSON" in said(result)
    assert not (tmp_path / "fixed.mcap").exists()


def test_a_malformed_message_in_a_chunk_whose_crc_checks_is_still_refused(unchunked, recorded, tmp_path):
    # the chunk's CRC was computed over the bad bytes: they were written so, which is no damage to pass over
    _, index, _, bad = flipped(unchunked, tmp_path / "flipped.mcap", "/altl/table", 2)
    chunked = rewritten(recorded, tmp_path / "chunked.mcap", chunked=True, edit=(index, bad))
    for args in (["replay", str(chunked)], ["recover", str(chunked), str(tmp_path / "fixed.mcap")]):
        result = runner.invoke(app, args)
        assert result.exit_code == 2, result.output
        assert f"message {index + 1} (/altl/table) is malformed: not valid JSON" in said(result)


def test_a_later_altl_s_message_of_a_shape_unknown_here_asks_for_an_upgrade_not_damage(unchunked, tmp_path):
    # valid JSON that this version does not know the shape of may be what that version added
    names = topics(unchunked)
    with unchunked.open("rb") as f:
        datas = [json.loads(message.data) for _, _, message in make_reader(f).iter_messages()]
    datas[0]["altl_version"] = "99.0.0"
    newer = rewritten(unchunked, tmp_path / "newer.mcap", edit=(0, json.dumps(datas[0]).encode()))
    k = names.index("/altl/answer")
    answer = dict(datas[k], kind="a-kind-of-a-later-altl")
    edited = rewritten(newer, tmp_path / "edited.mcap", edit=(k, json.dumps(answer).encode()))
    result = runner.invoke(app, ["replay", str(edited)])
    assert result.exit_code == 2, result.output
    assert "written by altl 99.0.0" in said(result) and "upgrade altl to read it" in said(result)
    assert "damage" not in result.output


def test_a_message_in_a_chunk_without_a_crc_is_damage_too(recorded, tmp_path):
    # one chunk for the whole session, uncompressed and without CRCs: nothing vouches for its messages
    bare = rewritten(recorded, tmp_path / "bare.mcap", chunked=True, compression=CompressionType.NONE,
                     enable_crcs=False)
    with bare.open("rb") as f:
        datas = [(channel.topic, message.data) for _, channel, message in make_reader(f).iter_messages()]
    index = [k for k, (topic, _) in enumerate(datas) if topic == "/altl/table"][2]
    data = bytearray(bare.read_bytes())
    at = data.find(datas[index][1])
    assert at > 0 and data.find(datas[index][1], at + 1) < 0
    data[at] ^= 0x01
    broken = tmp_path / "broken.mcap"
    broken.write_bytes(bytes(data))
    record = read_session(broken)
    assert [topic for topic, _ in record.messages] == [t for k, (t, _) in enumerate(datas) if k != index]
    assert record.damaged and not record.complete and record.lost == {"/altl/table": 1}
