"""Replay compares a topic only where the record can have it: a topic added to the compared ones later
is compared in the files that declare it, and an older file without it still replays.

An altl version with a new compared topic is simulated with one of today's: ``/altl/iteration`` is
taken out of the topics every version wrote (as if it had been added to ``COMPARED`` later), and the
older file is a real recording with that topic's channel and messages removed through mcap's Writer.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from mcap.reader import make_reader
from typer.testing import CliRunner

from altl.cli.app import app
from altl.sessions import replay as replay_module

runner = CliRunner()
LATER = "/altl/iteration"
ALWAYS = frozenset({"/altl/demonstration", "/altl/query", "/altl/answer", "/altl/update"})


@pytest.fixture
def session(paper_session: Path) -> Path:
    return paper_session


@pytest.fixture
def later_topic(monkeypatch: pytest.MonkeyPatch) -> None:
    """``/altl/iteration`` as a compared topic that came in a later version (``raising=False``: before
    the fix there was no such set, and the test must still run and fail there)."""
    monkeypatch.setattr(replay_module, "IN_EVERY_VERSION", ALWAYS, raising=False)


def _topics(path: Path) -> set[str]:
    with path.open("rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    return {c.topic for c in summary.channels.values()}


def test_a_file_made_before_a_compared_topic_existed_still_replays(session, tmp_path, rewrite, later_topic):
    older = rewrite(session, tmp_path / "older.mcap", keep=lambda topic: topic != LATER)
    assert LATER not in _topics(older) and "/altl/query" in _topics(older)
    result = runner.invoke(app, ["replay", str(older)])
    assert result.exit_code == 0, result.output


def test_a_later_topic_is_compared_in_a_file_that_has_it(session, tmp_path, rewrite, later_topic):
    def other_v(topic: str, message: dict, k: int) -> dict:
        return dict(message, V=message["V"] + 1) if topic == LATER and k == 2 else message

    changed = rewrite(session, tmp_path / "changed.mcap", change=other_v)
    result = runner.invoke(app, ["replay", str(changed)])
    assert result.exit_code == 1, result.output
    said = " ".join(result.output.split())
    assert f"({LATER}) differs in V" in said, said


def test_a_topic_every_version_wrote_is_compared_even_where_the_file_lacks_it(session, tmp_path, rewrite):
    # without the simulation /altl/iteration is one of those: a file without it did not come from altl as it is
    cut = rewrite(session, tmp_path / "cut.mcap", keep=lambda topic: topic != LATER)
    result = runner.invoke(app, ["replay", str(cut)])
    assert result.exit_code == 1, result.output
    assert f"replayed {LATER}" in " ".join(result.output.split()), result.output
