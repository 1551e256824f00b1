"""Simulated teachers by name: the kind a session file records is the name ``--teacher`` chose."""

from __future__ import annotations

from pathlib import Path

from typer.testing import CliRunner

from altl.cli.app import app
from altl.files.sessionfile import read_session
from altl.teachers import registry
from altl.teachers.oracle import OracleTeacher

runner = CliRunner()


class ForgotItsKind(OracleTeacher):
    """A built-in teacher as a contributor might add it, without ``kind = "indifferent"``."""


class KnowsItsKind(OracleTeacher):
    kind = "indifferent"


def _as_built_in(monkeypatch, name, factory):
    monkeypatch.setitem(registry.TEACHERS, name, factory)
    monkeypatch.setattr(registry, "BUILT_IN", registry.BUILT_IN | {name})


def test_a_built_in_teacher_whose_kind_is_not_its_name_is_refused(monkeypatch, tmp_path):
    _as_built_in(monkeypatch, "indifferent", ForgotItsKind)
    result = runner.invoke(app, ["evaluate", "sandwich", "--teacher", "indifferent", "--record", str(tmp_path)])
    assert result.exit_code == 1, result.output
    assert "built-in teacher 'indifferent' has kind 'oracle'" in result.output
    assert "kind = 'indifferent'" in result.output
    assert "Traceback" not in result.output
    assert list(tmp_path.glob("*.mcap")) == []  # no session file records it as the oracle


def test_a_built_in_teacher_of_its_own_kind_runs_and_is_recorded_by_it(monkeypatch, tmp_path):
    _as_built_in(monkeypatch, "indifferent", KnowsItsKind)
    result = runner.invoke(app, ["evaluate", "sandwich", "--teacher", "indifferent", "--record", str(tmp_path)])
    assert result.exit_code == 0, result.output
    [path] = tmp_path.glob("*.mcap")
    assert read_session(Path(path)).session["teacher"] == "indifferent"


def test_a_registered_teacher_that_inherits_the_oracles_kind_runs_under_its_name(monkeypatch, tmp_path):
    # docs/api.md: the class's own kind is not used for a teacher chosen by name
    monkeypatch.setitem(registry.TEACHERS, "inherits", ForgotItsKind)
    result = runner.invoke(app, ["evaluate", "sandwich", "--teacher", "inherits", "--record", str(tmp_path)])
    assert result.exit_code == 0, result.output
    [path] = tmp_path.glob("*.mcap")
    assert read_session(Path(path)).session["teacher"] == "inherits"
