"""docs/evaluate.md names every key of the JSON that evaluate --json and replay --json write, and every
built-in strategy."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from typer.testing import CliRunner

from altl.cli.app import app

ROOT = Path(__file__).resolve().parent.parent
DOC = (ROOT / "docs" / "evaluate.md").read_text()
runner = CliRunner()


def _section(start: str, end: str) -> str:
    return DOC.split(start, 1)[1].split(end, 1)[0]


def _named(text: str) -> set[str]:
    return set(re.findall(r"`([A-Za-z_]+)`", text))


@pytest.fixture(scope="module")
def document(tmp_path_factory) -> dict:
    d = tmp_path_factory.mktemp("doc")
    result = runner.invoke(app, ["evaluate", "coffee", "--trials", "2", "--noise", "0.1", "--teacher-error", "0.1",
                                 "--record", str(d / "rec"), "--json", str(d / "runs.json")])
    assert result.exit_code == 0, result.output
    return json.loads((d / "runs.json").read_text())


def test_every_key_of_a_run_has_a_row(document):
    table = _section("## A run\n", "\nA `trace` entry")
    rows = _named("\n".join(line.split("|")[1] for line in table.splitlines() if line.startswith("| `")))
    run = document["runs"][0]
    assert "session_file" in run
    assert set(run) - rows == set()
    assert set(run["location_quality"]) - _named(table) == set()


def test_every_key_of_a_trace_entry_and_a_summary_entry_is_named(document):
    trace = _section("\nA `trace` entry", "\n## ")
    keys = {k for run in document["runs"] for entry in run["trace"] for k in entry}
    assert keys - _named(trace) == set()
    summary = _section("\n## The summary\n", "\n### The summary table")
    assert set(document["summary"][0]) - _named(summary) == set()


def test_replay_json_keys_are_named():
    result = runner.invoke(app, ["replay", str(ROOT / "sessions" / "paper-sandwich.mcap"), "--json"])
    assert result.exit_code == 0, result.output
    run = json.loads(result.stdout)
    table = _section("## A run\n", "\nA `trace` entry")
    assert set(run["replay"]) - _named(table) == set()
    assert "replay" in _named(table)


def test_the_strategies_table_has_a_row_for_every_built_in_strategy():
    from altl.learning.strategies import BUILT_IN, STRATEGIES

    table = _section("## Strategies\n", "\nAll of them")
    rows = re.findall(r"^\| `([\w-]+)` \|", table, flags=re.M)
    assert rows == [name for name in STRATEGIES if name in BUILT_IN]


def _synopsis_values(option: str, separator: str) -> list[str]:
    synopsis = DOC.split("```\n", 2)[1]
    [values] = re.findall(rf"\[{option} ([^\]\s]+)\]", synopsis)
    return [v for v in values.split(separator) if v != "PLUGIN"]


def test_the_synopsis_names_exactly_the_built_in_strategies_teachers_and_recovery_rules():
    # a name added to a registry (or removed from the synopsis) must show in the synopsis, in order
    from altl.learning.recovery import RECOVERY_RULES
    from altl.learning.strategies import BUILT_IN, STRATEGIES
    from altl.teachers.registry import BUILT_IN as BUILT_IN_TEACHERS
    from altl.teachers.registry import TEACHERS

    assert _synopsis_values("--strategy", ",") == [name for name in STRATEGIES if name in BUILT_IN]
    assert _synopsis_values("--teacher", "|") == [name for name in TEACHERS if name in BUILT_IN_TEACHERS]
    assert _synopsis_values("--recovery", ",") == list(RECOVERY_RULES)


def test_the_recipes_say_the_synopsis_names_the_built_in_ones():
    recipes = " ".join((ROOT / "docs" / "architecture.md").read_text().split("## Where a change goes")[1].split())
    for recipe in ("**A query strategy**", "**A teacher**", "**A recovery rule**"):
        bullet = recipes.split(recipe, 1)[1].split("- **", 1)[0]
        assert "the synopsis of `docs/evaluate.md`" in bullet, recipe
