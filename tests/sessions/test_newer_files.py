"""A session file a later altl wrote: replay says so, names both versions and says to upgrade, instead
of passing it silently or calling what that version added "malformed". And replay's errors about the
session message name the file, without stray quotes, and print a bound as the integer it is.

The files are the committed paper session with its ``/altl/session`` message edited, written back
with mcap's own writer (schemas and channels kept), and replayed through the real command line.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from mcap.reader import make_reader
from mcap.writer import Writer
from typer.testing import CliRunner

from altl import __version__
from altl.cli.app import app

runner = CliRunner()
SANDWICH = Path(__file__).resolve().parents[2] / "sessions" / "paper-sandwich.mcap"
NEWER = "99.0.0"


def _edited(tmp_path: Path, edit) -> Path:
    """The paper sandwich session with its session message changed in place by ``edit``."""
    path = tmp_path / "edited.mcap"
    with SANDWICH.open("rb") as f, path.open("wb") as g:
        reader, writer = make_reader(f), Writer(g)
        writer.start()
        summary = reader.get_summary()
        schemas = {k: writer.register_schema(s.name, s.encoding, s.data) for k, s in summary.schemas.items()}
        channels = {k: writer.register_channel(c.topic, c.message_encoding, schemas.get(c.schema_id, 0), c.metadata)
                    for k, c in summary.channels.items()}
        for _, channel, message in reader.iter_messages():
            data = message.data
            if channel.topic == "/altl/session":
                session = json.loads(data)
                edit(session)
                data = json.dumps(session).encode()
            writer.add_message(channels[channel.id], message.log_time, data, message.publish_time, message.sequence)
        writer.finish()
    return path


def _error_line(result) -> str:
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("altl: error: "), result.stderr
    return lines[0]


def test_a_file_of_a_later_altl_that_replays_says_which_altl_wrote_it(tmp_path):
    # it replayed silently: a field the later version added is not compared, so the match was partial
    path = _edited(tmp_path, lambda s: s.update(altl_version=NEWER))
    result = runner.invoke(app, ["replay", str(path)])
    assert result.exit_code == 0, result.output
    assert (f"note: the file was written by altl {NEWER}, newer than this altl ({__version__}): only what this "
            "version knows of is compared; upgrade altl") in result.stderr


def test_export_says_which_altl_wrote_a_later_file(tmp_path):
    # it exported silently: the row holds only what this version knows of
    path = _edited(tmp_path, lambda s: s.update(altl_version=NEWER))
    result = runner.invoke(app, ["export", str(path), "--csv", str(tmp_path / "out.csv")])
    assert result.exit_code == 0, result.output
    assert (f"{path}: written by altl {NEWER}, newer than this altl ({__version__}): its row holds what this "
            "version knows of; upgrade altl") in " ".join(result.stderr.split())
    ours = runner.invoke(app, ["export", str(SANDWICH), "--csv", str(tmp_path / "ours.csv")])
    assert ours.exit_code == 0 and "newer" not in ours.stderr



def test_an_option_of_a_later_altl_is_not_called_malformed(tmp_path):
    path = _edited(tmp_path, lambda s: (s.update(altl_version=NEWER), s["options"].update(future_option=1)))
    result = runner.invoke(app, ["replay", str(path)])
    assert result.exit_code == 2
    line = _error_line(result)
    assert line.startswith(f"altl: error: {path}: the file was written by altl {NEWER}, newer than this altl "
                           f"({__version__}), which cannot replay it (options.future_option: unknown option")
    assert line.endswith("; upgrade altl to replay it") and "malformed" not in line


def test_an_unknown_option_in_a_file_of_this_altl_is_malformed_without_stray_quotes(tmp_path):
    path = _edited(tmp_path, lambda s: s["options"].update(future_option=1))
    line = _error_line(runner.invoke(app, ["replay", str(path)]))
    assert line.startswith(f"altl: error: {path}: the /altl/session message is malformed: options.future_option: "
                           "unknown option (expected ")
    assert "'options" not in line and "upgrade" not in line


def test_a_seed_out_of_range_prints_the_bound_as_an_integer(tmp_path):
    path = _edited(tmp_path, lambda s: s.update(seed=2**64))
    line = _error_line(runner.invoke(app, ["replay", str(path)]))
    assert line.endswith("malformed: seed: 18446744073709551616 is outside [0, 9223372036854775807]")


def test_a_bad_recorded_task_definition_names_the_file(tmp_path):
    path = _edited(tmp_path, lambda s: s["task"]["actions"][0].update(criteria={"weight": "heavy"}))
    result = runner.invoke(app, ["replay", str(path)])
    assert result.exit_code == 2
    assert _error_line(result).startswith(f"altl: error: {path}: the recorded task definition is malformed: "
                                          "actions[0].criteria.weight: unknown attribute")


def test_a_message_a_later_altl_shaped_otherwise_says_to_upgrade(tmp_path):
    path = _edited(tmp_path, lambda s: s.update(altl_version=NEWER, noise="high"))
    line = _error_line(runner.invoke(app, ["replay", str(path)]))
    assert line.startswith(f"altl: error: {path}: the file was written by altl {NEWER}, newer than this altl "
                           f"({__version__}), which cannot read its message 1 (/altl/session: noise:")
    assert line.endswith("upgrade altl to read it")
    exported = runner.invoke(app, ["export", str(path)])
    assert exported.exit_code == 1
    assert f"{path}: left out: the file was written by altl {NEWER}" in exported.stderr


def test_a_divergence_in_a_file_of_a_later_altl_names_the_version(tmp_path):
    path = _edited(tmp_path, lambda s: s.update(altl_version=NEWER, seed=5))
    result = runner.invoke(app, ["replay", str(path)])
    assert result.exit_code == 1
    assert _error_line(result).endswith(f"(the file was written by altl {NEWER}, newer than this altl "
                                        f"({__version__}): upgrade altl to replay it)")


@pytest.mark.parametrize("version", [__version__, "0.0.1", "0.1"])
def test_a_file_of_this_altl_or_an_earlier_one_replays_without_a_word_on_versions(tmp_path, version):
    path = _edited(tmp_path, lambda s: s.update(altl_version=version))
    result = runner.invoke(app, ["replay", str(path)])
    assert result.exit_code == 0 and "newer" not in result.output
