"""Replay compares every field a record's schemas declare: a value left out is ``None``, not "newer than the file"."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from altl.cli.app import app

runner = CliRunner()


@pytest.fixture
def session(paper_session: Path) -> Path:
    return paper_session


def _without(topic: str, field: str, nth: int = 1):
    def change(t: str, message: dict, k: int) -> dict:
        if t == topic and field in message:
            seen = change.count = getattr(change, "count", 0) + 1
            if seen == nth:
                return {key: v for key, v in message.items() if key != field}
        return message
    return change


def test_the_copy_with_nothing_changed_replays(session, tmp_path, rewrite):
    copy = rewrite(session, tmp_path / "same.mcap", lambda t, m, k: m)
    result = runner.invoke(app, ["replay", str(copy)])
    assert result.exit_code == 0, result.output


@pytest.mark.parametrize(("topic", "field"), [
    ("/altl/query", "object"), ("/altl/query", "info_gain"), ("/altl/query", "n_best"),
    ("/altl/query", "feature"), ("/altl/answer", "settled"), ("/altl/answer", "action"),
])
def test_a_value_left_out_of_one_message_is_a_difference(session, tmp_path, rewrite, topic, field):
    bad = rewrite(session, tmp_path / "cut.mcap", _without(topic, field))
    result = runner.invoke(app, ["replay", str(bad)])
    assert result.exit_code == 1, result.output
    said = " ".join(result.output.split())
    assert "differs" in said and f"recorded {topic}" in said and f"'{field}': None" in said, said


def test_a_field_the_schema_does_not_declare_is_not_compared(session, tmp_path, rewrite):
    # as a file of an altl version before n_best existed: neither its schema nor its messages have it
    def no_n_best(topic: str, schema: dict) -> dict:
        if topic == "/altl/query":
            schema = dict(schema, properties={k: v for k, v in schema["properties"].items() if k != "n_best"})
        return schema

    older = rewrite(session, tmp_path / "older.mcap",
                     lambda t, m, k: {key: v for key, v in m.items() if key != "n_best"}, no_n_best)
    result = runner.invoke(app, ["replay", str(older)])
    assert result.exit_code == 0, result.output


def test_a_session_message_without_its_recovery_rule_is_named_so(session, tmp_path, rewrite):
    bad = rewrite(session, tmp_path / "norule.mcap", _without("/altl/session", "recovery"))
    result = runner.invoke(app, ["replay", str(bad)])
    assert result.exit_code == 2
    [line] = [line for line in result.output.splitlines() if line.strip()] or [""]
    assert "recovery" in line and "'recovery'\"" not in line and "Traceback" not in result.output, result.output


@pytest.fixture(scope="module")
def contradicted(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A session with one contradiction (trial 0 of seed 0: the checking demonstration of action 4)."""
    root = tmp_path_factory.mktemp("noisy")
    result = runner.invoke(app, ["evaluate", "sandwich", "--scene", "random", "--noise", "0.1", "--recovery", "verify",
                                 "--record", str(root)])
    assert result.exit_code == 0, result.output
    [path] = root.glob("*.mcap")
    return path


def _contradiction(text):  # noqa: ANN001, ANN202 - what the update's contradiction becomes
    def change(t: str, message: dict, k: int) -> dict:
        if t == "/altl/update" and message.get("contradiction"):
            return dict(message, contradiction=text(message["contradiction"]))
        return message
    return change


def test_a_contradiction_worded_as_older_files_word_it_replays(contradicted, tmp_path, rewrite):
    # files recorded before executions were counted apart counted them among the answers
    def older(said: str) -> str:
        assert "3 earlier answers and the objects used in 9 earlier executions" in said
        return said.replace("the earlier demonstration, 3 earlier answers and the objects used in 9 earlier executions",
                            "the earlier demonstration and 12 earlier answers")

    copy = rewrite(contradicted, tmp_path / "older.mcap", _contradiction(older))
    result = runner.invoke(app, ["replay", str(copy)])
    assert result.exit_code == 0, result.output


def test_an_update_that_met_no_contradiction_where_the_rerun_meets_one_is_a_difference(contradicted, tmp_path, rewrite):
    copy = rewrite(contradicted, tmp_path / "none.mcap", _contradiction(lambda said: None))
    result = runner.invoke(app, ["replay", str(copy)])
    assert result.exit_code == 1, result.output
    assert "differs in contradiction" in " ".join(result.output.split())
