"""One model set: a session file's task is dumped and read back by it, and its JSON Schema is real."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from mcap.reader import make_reader
from typer.testing import CliRunner

from altl.cli.app import app
from altl.core.options import Options
from altl.errors import InputError, SessionFileError
from altl.files.sessionfile import read_session
from altl.files.taskdata import task_from_dict, task_to_dict
from altl.files.taskfile import load_task, resolve_task
from altl.files.yamlnodes import plain_value

SESSIONS = Path(__file__).resolve().parents[2] / "sessions"


def _recorded(tmp_path: Path) -> tuple[dict, dict]:
    """The ``/altl/session`` schema and message of a session the CLI records."""
    result = CliRunner().invoke(app, ["evaluate", "coffee", "--trials", "1", "--record", str(tmp_path)])
    assert result.exit_code == 0, result.output
    (path,) = tmp_path.glob("*.mcap")
    with path.open("rb") as f:
        for schema, _channel, message in make_reader(f).iter_messages(topics=["/altl/session"]):
            return json.loads(schema.data), json.loads(message.data)
    raise AssertionError("no /altl/session message")


def test_a_recorded_task_validates_against_the_task_schema_in_the_file(tmp_path):
    schema, message = _recorded(tmp_path)
    task_schema = schema["properties"]["task"]
    assert {"name", "domain", "actions", "demonstrations", "scenes", "options"} <= set(task_schema["properties"])
    jsonschema.Draft202012Validator(task_schema).validate(message["task"])
    assert [a["label"] for a in message["task"]["actions"]] == ["saucer", "cup", "coffee"]
    broken = json.loads(json.dumps(message["task"]))
    # The file's schema keeps only Foxglove's keywords (types, not lengths or bounds): a wrong type
    # is caught there, a wrong length by the task model on reading.
    broken["actions"][0]["expectations"]["std"] = "5.0"
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(broken, task_schema)
    del broken["actions"]
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(broken, task_schema)


def test_a_task_survives_the_session_file_round_trip():
    task = load_task(resolve_task("sandwich"))
    again = task_from_dict(json.loads(json.dumps(task_to_dict(task))))
    assert (again.name, again.domain, again.actions) == (task.name, task.domain, task.actions)
    assert (again.demonstrations, dict(again.scenes), dict(again.options)) == (
        task.demonstrations, dict(task.scenes), dict(task.options))


def test_the_committed_sessions_older_step_shape_still_reads():
    task = task_from_dict(read_session(SESSIONS / "paper-sandwich.mcap").session["task"])
    first = [task.domain.describe(step.obj) for step in task.demonstrations[0]]
    assert first == ["large blue rectangle", "small yellow triangle", "small red circle", "small green rectangle"]


def test_a_malformed_recorded_task_names_the_field():
    data = task_to_dict(load_task(resolve_task("coffee")))
    data["actions"][1]["criteria"] = {"shape": "hexagon"}
    with pytest.raises(SessionFileError, match=r"actions\[1\]\.criteria\.shape: 'hexagon' is not a value of shape"):
        task_from_dict(data)


@pytest.mark.parametrize(
    ("overrides", "field", "message"),
    [
        ({"update_threshold": -0.1}, "options.update_threshold", "must be between 0 and 1, got -0.1"),
        ({"distance_threshold": 0}, "options.distance_threshold", "must be above 0 and at most 100, got 0"),
        ({"max_demo_queries": True}, "options.max_demo_queries", "expected a whole number, got true"),
        ({"confidence_threshold": "high"}, "options.confidence_threshold", "expected a number, got 'high'"),
        ({"location_prior_std": [1.0, 0.0]}, "options.location_prior_std[1]",
         "must be between 0.01 and 100, got 0.0"),
        ({"accept_radius": float("inf")}, "options.accept_radius", "must be a finite number, got inf"),
    ],
)
def test_option_overrides_are_checked_against_their_ranges(overrides, field, message):
    with pytest.raises(InputError) as info:
        Options().with_overrides(overrides)
    assert (info.value.field, info.value.message) == (field, message)


def test_options_keep_names_defaults_and_dict_form():
    options = Options().with_overrides({"location_prior_std": [2, 1], "allow_empty": True})
    assert options.location_prior_std == (2.0, 1.0) and options.allow_empty
    assert options.to_dict()["location_prior_std"] == [2.0, 1.0]
    assert Options().with_overrides(options.to_dict()) == options
    assert Options().to_dict()["confidence_threshold"] == 0.7


_VALUES = st.one_of(st.text(max_size=30), st.sampled_from(["[1, 2]", "[1]", "{a: 1}", "no", "1e999", ".nan",
                                                          "!!int x", "&a [*a]", "- -", "~", "0x10", "'1'"]))


@settings(max_examples=200, deadline=None)
@given(st.sampled_from(sorted(Options().to_dict())), _VALUES)
def test_any_set_value_is_accepted_or_one_input_error(name, text):
    try:
        Options().with_overrides({name: plain_value(text, f"--set {name}")})
    except InputError as error:
        assert error.message and error.field and "\n" not in error.message


_JSON = st.recursive(st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=5),
                     lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=8), inner,
                                                                                 max_size=3),
                     max_leaves=10)
_TASK = task_to_dict(load_task(resolve_task("coffee")))


def _paths(data: object, at: tuple = ()) -> list[tuple]:
    if isinstance(data, dict):
        return [at, *(p for k, v in data.items() for p in _paths(v, (*at, k)))]
    if isinstance(data, list):
        return [at, *(p for i, v in enumerate(data) for p in _paths(v, (*at, i)))]
    return [at]


@settings(max_examples=200, deadline=None)
@given(st.sampled_from(_paths(_TASK)[1:]), _JSON)
def test_a_mutated_recorded_task_reads_or_is_a_session_file_error(path, value):
    data = json.loads(json.dumps(_TASK))
    parent = data
    for part in path[:-1]:
        parent = parent[part]
    parent[path[-1]] = value
    try:
        task_from_dict(data)
    except SessionFileError as error:
        assert "malformed" in str(error)
