"""Task and domain files: the bundled ones match the paper, bad ones fail at the right line and field."""

from __future__ import annotations

import json
import re
import shutil
import tempfile
import textwrap
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from altl.core.domain import Domain, Task
from altl.core.options import task_options
from altl.errors import InputError
from altl.files.taskdata import task_from_dict, task_to_dict
from altl.files.taskfile import (
    bundled_task_paths,
    bundled_tasks_dir,
    load_any,
    load_domain,
    load_task,
    resolve_task,
)

TASKS = bundled_tasks_dir()
BLOCKS = TASKS / "domains" / "blocks.yaml"
SANDWICH = TASKS / "sandwich.yaml"
COFFEE = TASKS / "coffee.yaml"

# A small valid task against the bundled blocks domain; each bad-input test breaks one thing in it.
TASK = textwrap.dedent("""\
    name: tower
    domain: domains/blocks.yaml
    actions:
      - label: base
        criteria: {shape: rectangle}
        expectations: {mean: [0.0, 23.0], std: [5.0, 2.0]}
      - label: top
        criteria: {color: red, shape: circle}
        expectations: {mean: [0.0, 26.5], std: [5.0, 2.0]}
    demonstrations:
      - [large blue rectangle, {size: small, color: red, shape: circle, at: [1.5, 26]}]
    scenes:
      paper:
        - {id: 1, size: large, color: green, shape: rectangle}
        - {id: 2, object: small red circle}
    """)


def _write(folder: Path, text: str, name: str = "task.yaml") -> Path:
    """Write ``text`` as a task beside a copy of the bundled domain."""
    (folder / "domains").mkdir(exist_ok=True)
    shutil.copy(BLOCKS, folder / "domains" / "blocks.yaml")
    path = folder / name
    path.write_text(text, encoding="utf-8")
    return path


def _line(text: str, marker: str) -> int:
    """1-based line of the first occurrence of ``marker``."""
    return text[: text.index(marker)].count("\n") + 1


def _fails(path: Path, line: int | None, field: str | None, message: str, load=load_task) -> InputError:
    with pytest.raises(InputError) as info:
        load(path)
    error = info.value
    assert error.where is not None and error.where.split(":")[0] == str(path)
    if line is not None:
        assert error.where.startswith(f"{path}:{line}:"), error.render()
    assert error.field == field, error.render()
    assert re.search(message, error.message), error.render()
    assert str(path) in str(error)
    return error


def _bad_task(tmp_path: Path, old: str, new: str, marker: str, field: str | None, message: str) -> InputError:
    assert old in TASK
    text = TASK.replace(old, new, 1)
    path = _write(tmp_path, text)
    return _fails(path, _line(text, marker), field, message)


# -- the bundled files ---------------------------------------------------------------------------------
def test_blocks_domain_is_the_papers():
    domain = load_domain(BLOCKS)
    assert domain.attributes == (
        ("color", ("red", "yellow", "blue", "green")),
        ("size", ("small", "large")),
        ("shape", ("circle", "triangle", "rectangle", "square")),
    )
    assert domain.hypothesis_count() == 74
    assert domain.tile_by == "size"
    assert (domain.tiles["small"].width_cm, domain.tiles["small"].thickness_cm) == (8.0, 3.0)
    assert (domain.tiles["large"].width_cm, domain.tiles["large"].thickness_cm) == (12.0, 4.0)
    assert domain.surface_cm == 21.0
    assert domain.colors["yellow"] == "#f2c318"
    assert domain.phrase == ("size", "color", "shape")


def _described(task: Task) -> tuple[list[list[str]], dict[str, list[tuple[int | None, str]]]]:
    demos = [[task.domain.describe(step.obj) for step in demo] for demo in task.demonstrations]
    scenes = {name: [(o.id, task.domain.describe(o)) for o in objs] for name, objs in task.scenes.items()}
    return demos, scenes


def test_sandwich_is_the_papers_in_execution_order():
    task = load_task(SANDWICH)
    assert task.source == SANDWICH.resolve()
    assert [a.label for a in task.actions] == ["bread (bottom)", "cheese", "meat", "bread (top)"]
    assert [a.criteria.as_mapping(task.domain) for a in task.actions] == [
        {"shape": "rectangle"},
        {"color": "yellow", "size": "small"},
        {"color": "red", "shape": "circle"},
        {"shape": "rectangle"},
    ]
    assert all(a.expectation.std == (5.0, 2.0) and a.expectation.mean[0] == 0.0 for a in task.actions)
    demos, scenes = _described(task)
    assert demos == [
        ["large blue rectangle", "small yellow triangle", "small red circle", "small green rectangle"],
        ["large green rectangle", "small yellow square", "large red circle", "small yellow rectangle"],
    ]
    assert scenes == {
        "paper": [
            (1, "small blue rectangle"),
            (2, "small red circle"),
            (3, "small yellow circle"),
            (4, "large green rectangle"),
        ]
    }
    assert task.options == {}


def test_coffee_is_the_papers_with_its_ids():
    task = load_task(COFFEE)
    assert [a.label for a in task.actions] == ["saucer", "cup", "coffee"]
    assert [a.criteria.as_mapping(task.domain) for a in task.actions] == [
        {"size": "large"},
        {"shape": "square"},
        {"color": "blue", "shape": "triangle"},
    ]
    demos, scenes = _described(task)
    assert demos == [
        ["large green rectangle", "small yellow square", "small blue triangle"],
        ["large green square", "large yellow square", "large blue triangle"],
    ]
    assert scenes == {
        "paper": [(2, "small blue triangle"), (1, "small green square"), (3, "large red rectangle")]
    }


def test_bundled_tasks_are_listed_and_resolved(tmp_path):
    assert bundled_task_paths() == [COFFEE, TASKS / "lunch.yaml", SANDWICH]
    assert resolve_task(None) == SANDWICH
    assert resolve_task("coffee") == COFFEE
    assert resolve_task("coffee.yaml") == COFFEE
    own = _write(tmp_path, TASK)
    assert resolve_task(str(own)) == own
    with pytest.raises(InputError, match="bundled: coffee, lunch, sandwich"):
        resolve_task("tea")
    with pytest.raises(InputError, match="folder"):
        resolve_task(str(tmp_path))


def test_load_any_tells_a_task_from_a_domain(tmp_path):
    assert isinstance(load_any(BLOCKS), Domain)
    assert isinstance(load_any(SANDWICH), Task)
    path = _write(tmp_path, "name: x\nthings: []\n")
    _fails(path, 1, None, "neither a task file", load=load_any)


def test_demonstration_steps_carry_at_and_every_object_form(tmp_path):
    task = load_task(_write(tmp_path, TASK))
    (demo,) = task.demonstrations
    assert [s.at for s in demo] == [None, (1.5, 26.0)]
    assert [task.domain.describe(o) for o in task.scenes["paper"]] == [
        "large green rectangle",
        "small red circle",
    ]
    text = TASK.replace("[large blue rectangle,", "[{object: large blue rectangle, at: [-2, 23.5]},")
    assert load_task(_write(tmp_path, text)).demonstrations[0][0].at == (-2.0, 23.5)


def test_yaml_1_1_booleans_stay_strings(tmp_path):
    (tmp_path / "domains").mkdir()
    (tmp_path / "domains" / "switches.yaml").write_text(
        textwrap.dedent("""\
        name: switches
        attributes:
          answer: [yes, no]
          switch: [on, off]
          when: [2024-01-02, 1:30, 017]
        tiles: {by: answer, yes: {width: 5, thickness: 1}, no: {width: 5, thickness: 2}}
        table: {surface: 0}
        """)
    )
    (tmp_path / "task.yaml").write_text(
        textwrap.dedent("""\
        name: switch-off
        domain: domains/switches.yaml
        actions:
          - label: flip
            criteria: {answer: no, switch: off}
            expectations: {mean: [0, 1], std: [1, 1]}
        demonstrations: [[no off 017]]
        scenes:
          s: [{id: 1, answer: no, switch: off, when: 1:30}]
        options: {allow_empty: true}
        """)
    )
    task = load_task(tmp_path / "task.yaml")
    assert task.domain.attributes[:2] == (("answer", ("yes", "no")), ("switch", ("on", "off")))
    assert task.domain.values("when") == ("2024-01-02", "1:30", "017")
    assert task.actions[0].criteria.as_mapping(task.domain) == {"answer": "no", "switch": "off"}
    assert task.domain.object_values(task.scenes["s"][0])["when"] == "1:30"
    assert task.options == {"allow_empty": True}


def test_numbers_where_text_is_meant_stay_as_written(tmp_path):
    (tmp_path / "d.yaml").write_text(textwrap.dedent("""\
        name: ratios
        attributes:
          ratio: [0.5, 1e3, 1.50, +1, 1, 1.0, .inf, 1000.0]
          size: [small, large]
        tiles: {by: size, small: {width: 8, thickness: 3}, large: {width: 12, thickness: 4}}
        table: {surface: 21}
        """))
    (tmp_path / "t.yaml").write_text(textwrap.dedent("""\
        name: ratio
        domain: d.yaml
        actions:
          - label: base
            criteria: {ratio: 1e3}
            expectations: {mean: [0, 22.96], std: [5, 2]}
        demonstrations: [[large 1e3], [{ratio: 1e3, size: small}]]
        scenes:
          s: [{id: 1, ratio: 1.50, size: small}, {id: 2, ratio: 1e3, size: large}]
        options: {confidence_threshold: 7e-1}
        """))
    task = load_task(tmp_path / "t.yaml")
    # each value is the word written: 1e3 is not 1000.0, 1.50 not 1.5, +1 not 1, and 1 not 1.0
    assert task.domain.values("ratio") == ("0.5", "1e3", "1.50", "+1", "1", "1.0", ".inf", "1000.0")
    assert task.actions[0].criteria.as_mapping(task.domain) == {"ratio": "1e3"}
    described = [task.domain.describe(step.obj) for demo in task.demonstrations for step in demo]
    assert described == ["1e3 large", "1e3 small"]
    assert task.domain.object_values(task.scenes["s"][0])["ratio"] == "1.50"
    assert task_options(task).confidence_threshold == 0.7  # where a number is meant it is the number
    # and the session file keeps the words: a replay reads the same task
    assert task_from_dict(json.loads(json.dumps(task_to_dict(task)))).domain.values("ratio") == task.domain.values(
        "ratio")


def test_options_are_validated_and_kept_raw(tmp_path):
    text = TASK + "options: {confidence_threshold: 0.5, location_prior_std: [2, 1]}\n"
    assert load_task(_write(tmp_path, text)).options == {
        "confidence_threshold": 0.5,
        "location_prior_std": [2, 1],
    }
    bad = TASK + "options:\n  max_demo_queries: 1\n  confidence: 0.5\n"
    _fails(_write(tmp_path, bad), _line(bad, "confidence:"), "options.confidence", "unknown option")
    bad = TASK + "options:\n  confidence_threshold: 1.5\n"
    error = _fails(
        _write(tmp_path, bad),
        _line(bad, "confidence_threshold"),
        "options.confidence_threshold",
        "must be between 0 and 1, got 1.5",
    )
    assert error.where.endswith(":25")  # the value's column, not the key's


# -- the file itself -----------------------------------------------------------------------------------
def test_missing_file_and_folder(tmp_path):
    _fails(tmp_path / "absent.yaml", None, None, "cannot read the file: No such file")
    with pytest.raises(InputError, match="cannot read"):
        load_task(tmp_path)


def test_empty_file(tmp_path):
    _fails(_write(tmp_path, "# nothing here\n"), 1, None, "empty")


def test_top_level_must_be_a_mapping(tmp_path):
    _fails(_write(tmp_path, "- a\n- b\n"), 1, None, "expected a mapping at the top level, got a list")


def test_yaml_syntax_error_has_the_problem_line(tmp_path):
    text = TASK.replace(
        "    criteria: {color: red, shape: circle}", "    criteria: {color: red, shape: circle"
    )
    _fails(_write(tmp_path, text), _line(text, "    expectations: {mean: [0.0, 26.5]"), None, "invalid YAML")


def test_two_documents_are_refused(tmp_path):
    text = TASK + "---\nname: again\n"
    _fails(_write(tmp_path, text), _line(text, "---"), None, "single document")


def test_non_utf8_file(tmp_path):
    path = _write(tmp_path, "")
    path.write_bytes(TASK.replace("tower", "tow\xe9r").encode("latin-1"))
    _fails(path, 1, None, r"not UTF-8 text \(byte 0xe9\)")


def test_control_character(tmp_path):
    _fails(_write(tmp_path, TASK.replace("label: top", "label: t\x01op")), 7, None, "not allowed")


# -- task files ------------------------------------------------------------------------------------------
def test_wrong_type_a_number_where_a_list_belongs(tmp_path):
    _bad_task(
        tmp_path,
        "mean: [0.0, 23.0]",
        "mean: 23",
        "mean: 23",
        "actions[0].expectations.mean",
        "expected a list, got 23",
    )


def test_wrong_type_a_list_where_a_string_belongs(tmp_path):
    _bad_task(
        tmp_path,
        "label: top",
        "label: [top]",
        "label: [top]",
        "actions[1].label",
        "expected a string, got a list",
    )


def test_unknown_key_is_an_error(tmp_path):
    _bad_task(
        tmp_path,
        "    criteria: {shape: rectangle}",
        "    criteria: {shape: rectangle}\n    colour: red",
        "colour: red",
        "actions[0].colour",
        "unknown key",
    )


def test_duplicate_key_errors_at_the_second(tmp_path):
    text = TASK + "name: tower again\n"
    _fails(
        _write(tmp_path, text),
        _line(text, "name: tower again"),
        "name",
        r"duplicate key 'name' \(first at line 1\)",
    )


def test_criteria_naming_one_attribute_twice(tmp_path):
    error = _bad_task(
        tmp_path,
        "{color: red, shape: circle}",
        "{color: red, shape: circle, color: blue}",
        "color: red, shape: circle",
        "actions[1].criteria.color",
        "duplicate key 'color'",
    )
    column = "    criteria: {color: red, shape: circle, color: blue}".index("color: blue") + 1
    assert error.where.endswith(f":{column}")


def test_unknown_attribute_in_criteria(tmp_path):
    error = _bad_task(
        tmp_path,
        "{color: red, shape: circle}",
        "{colour: red, shape: circle}",
        "colour",
        "actions[1].criteria.colour",
        "unknown attribute .the domain has color, size, shape",
    )
    assert error.render().endswith(
        "actions[1].criteria.colour: unknown attribute (the domain has color, size, shape)"
    )


def test_unknown_value_in_criteria(tmp_path):
    _bad_task(
        tmp_path,
        "{shape: rectangle}",
        "{shape: oblong}",
        "oblong",
        "actions[0].criteria.shape",
        "'oblong' is not a value of shape",
    )


def test_empty_criteria_need_allow_empty(tmp_path):
    _bad_task(tmp_path, "{shape: rectangle}", "{}", "{}", "actions[0].criteria", "allow_empty")


def test_zero_std(tmp_path):
    _bad_task(
        tmp_path,
        "std: [5.0, 2.0]}\n  - label: top",
        "std: [5.0, 0]}\n  - label: top",
        "std: [5.0, 0]",
        "actions[0].expectations.std[1]",
        r"must be above 0.01 and at most 100, got 0",
    )


def test_a_task_with_no_actions(tmp_path):
    text = "name: nothing\ndomain: domains/blocks.yaml\nactions: []\n"
    _fails(_write(tmp_path, text), 3, "actions", "at least one action")


def test_missing_required_key(tmp_path):
    _bad_task(
        tmp_path,
        "    expectations: {mean: [0.0, 26.5], std: [5.0, 2.0]}\n",
        "",
        "  - label: top",
        "actions[1].expectations",
        "required key is missing",
    )


def test_duplicate_labels(tmp_path):
    _bad_task(
        tmp_path,
        "label: top",
        "label: base",
        "  - label: base\n    criteria: {color",
        "actions[1].label",
        "also that of actions",
    )


def test_domain_path_that_does_not_exist(tmp_path):
    _bad_task(
        tmp_path,
        "domains/blocks.yaml",
        "domains/bricks.yaml",
        "domains/bricks",
        "domain",
        "domain file not found",
    )


def test_errors_in_the_domain_name_the_domain_file(tmp_path):
    path = _write(tmp_path, TASK)
    domain = tmp_path / "domains" / "blocks.yaml"
    text = domain.read_text().replace("width: 12.0", "width: -12.0")
    domain.write_text(text)
    _fails(
        domain,
        _line(text, "width: -12.0"),
        "tiles.large.width",
        "must be between 0.1 and 100, got -12.0",
        load=load_domain,
    )
    with pytest.raises(InputError, match="tiles.large.width") as info:
        load_task(path)
    assert info.value.where.startswith(f"{domain}:")


def test_demonstration_with_the_wrong_number_of_steps(tmp_path):
    _bad_task(
        tmp_path,
        "  - [large blue rectangle, {",
        "  - [{",
        "  - [{",
        "demonstrations[0]",
        "has 1 steps, but the task has 2 actions",
    )


def test_demonstration_step_that_breaks_the_criteria(tmp_path):
    _bad_task(
        tmp_path,
        "[large blue rectangle,",
        "[large blue square,",
        "large blue square",
        "demonstrations[0][0]",
        "large blue square does not meet the criteria of 'base'.*contradict",
    )


def test_demonstration_step_with_an_unknown_value(tmp_path):
    _bad_task(
        tmp_path,
        "[large blue rectangle,",
        "[large purple rectangle,",
        "large purple",
        "demonstrations[0][0]",
        "'purple' is not a value of any attribute",
    )


def test_demonstration_step_that_lacks_an_attribute(tmp_path):
    _bad_task(
        tmp_path,
        "{size: small, color: red, shape: circle, at",
        "{size: small, shape: circle, at",
        "{size: small, shape",
        "demonstrations[0][1].color",
        "lacks color",
    )


def test_demonstration_at_must_be_two_numbers(tmp_path):
    _bad_task(tmp_path, "at: [1.5, 26]", "at: [1.5]", "at: [1.5]", "demonstrations[0][1].at", "two numbers")


def test_unknown_attribute_in_a_scene_object(tmp_path):
    _bad_task(
        tmp_path,
        "{id: 1, size: large, color: green,",
        "{id: 1, size: large, colour: green,",
        "colour",
        "scenes.paper[0].colour",
        "unknown attribute",
    )


def test_object_and_attributes_together(tmp_path):
    _bad_task(
        tmp_path,
        "{id: 2, object: small red circle}",
        "{id: 2, object: small red circle, size: small}",
        "object: small red circle, size",
        "scenes.paper[1].size",
        "either 'object' or the attributes",
    )


def test_duplicate_scene_ids(tmp_path):
    _bad_task(
        tmp_path,
        "{id: 2, object",
        "{id: 1, object",
        "{id: 1, object",
        "scenes.paper[1].id",
        "id 1 is used twice in scene 'paper'",
    )


def test_scene_id_must_be_a_positive_whole_number(tmp_path):
    _bad_task(
        tmp_path,
        "{id: 2, object",
        "{id: 0, object",
        "{id: 0, object",
        "scenes.paper[1].id",
        "must be positive",
    )
    _bad_task(
        tmp_path,
        "{id: 2, object",
        "{id: 2.5, object",
        "{id: 2.5, object",
        "scenes.paper[1].id",
        "expected a whole number",
    )


def test_a_scene_id_is_at_most_what_a_json_reader_holds_exactly(tmp_path):
    # id: 99999999999999999999999999 was accepted and recorded; Foxglove read it as another number
    for big in (10**26, 2**53):
        _bad_task(
            tmp_path,
            "{id: 2, object",
            f"{{id: {big}, object",
            f"{{id: {big}, object",
            "scenes.paper[1].id",
            re.escape("must be at most 2^53 - 1 (9007199254740991, the largest whole number JSON readers hold "
                      f"exactly), got {big}"),
        )


def test_the_largest_scene_id_is_recorded_as_a_json_reader_reads_it(tmp_path):
    from mcap.reader import make_reader
    from typer.testing import CliRunner

    from altl.cli.app import app

    largest = 2**53 - 1
    folder = tmp_path / "tasks"
    shutil.copytree(TASKS, folder)
    task = folder / "sandwich.yaml"
    task.write_text(task.read_text().replace("{id: 1,", f"{{id: {largest},", 1))
    result = CliRunner().invoke(app, ["evaluate", str(task), "--record", str(tmp_path / "rec")])
    assert result.exit_code == 0, result.output
    (path,) = (tmp_path / "rec").glob("*.mcap")
    with path.open("rb") as f:
        (_, _, message), = make_reader(f).iter_messages(topics=["/altl/session"])
    as_doubles = json.loads(message.data, parse_int=float)  # numbers as JavaScript (Foxglove) holds them
    assert int(max(o["id"] for o in as_doubles["scene"])) == largest  # read back exactly
    assert CliRunner().invoke(app, ["replay", str(path)]).exit_code == 0


def test_scene_object_needs_an_id(tmp_path):
    _bad_task(
        tmp_path, "{id: 2, object", "{object", "{object", "scenes.paper[1].id", "required key is missing"
    )


def test_unsatisfiable_scene_names_scene_and_action(tmp_path):
    _bad_task(
        tmp_path,
        "{id: 2, object: small red circle}",
        "{id: 2, object: small red square}",
        "  paper:",
        "scenes.paper",
        "scene 'paper' is unsatisfiable: no object in it meets the criteria of 'top'",
    )


def test_a_shared_value_in_an_object_string_is_read_as_the_attribute_left(tmp_path):
    (tmp_path / "domains").mkdir()
    (tmp_path / "domains" / "fruit.yaml").write_text(
        textwrap.dedent("""\
        name: fruit
        attributes: {color: [orange, green], kind: [orange, lime]}
        tiles: {by: kind, orange: {width: 5, thickness: 5}, lime: {width: 3, thickness: 3}}
        table: {surface: 0}
        """)
    )
    text = textwrap.dedent("""\
        name: bowl
        domain: domains/fruit.yaml
        actions:
          - {label: one, criteria: {kind: lime}, expectations: {mean: [0, 1], std: [1, 1]}}
        demonstrations:
          - [orange lime]
        """)
    path = tmp_path / "task.yaml"
    path.write_text(text)
    task = load_task(path)  # lime is only a kind, so this orange is the colour
    assert task.domain.object_values(task.demonstrations[0][0].obj) == {"color": "orange", "kind": "lime"}
    path.write_text(text.replace("[orange lime]", "[orange]"))
    _fails(path, 6, "demonstrations[0][0]", "'orange' is ambiguous: a value of color and kind")


# -- domain files ------------------------------------------------------------------------------------------
def _bad_domain(tmp_path: Path, old: str, new: str, marker: str, field: str | None, message: str) -> None:
    text = BLOCKS.read_text()
    assert old in text
    text = text.replace(old, new, 1)
    path = tmp_path / "domain.yaml"
    path.write_text(text)
    _fails(path, _line(text, marker), field, message, load=load_domain)
    _fails(path, _line(text, marker), field, message, load=load_any)


def test_zero_tile_thickness(tmp_path):
    _bad_domain(
        tmp_path,
        "thickness: 3.0",
        "thickness: 0",
        "thickness: 0",
        "tiles.small.thickness",
        "must be between 0.1 and 100, got 0",
    )


def test_missing_tile_geometry(tmp_path):
    _bad_domain(
        tmp_path,
        "  large: {width: 12.0, thickness: 4.0}\n",
        "",
        "  by: size",
        "tiles.large",
        "no tile geometry for size large",
    )


def test_a_tile_value_named_by_is_refused_at_tiles_by(tmp_path):
    # under tiles, "by" names the attribute, so a value "by" can never get a geometry of its own
    _bad_domain(tmp_path, "size: [small, large]", "size: [small, large, by]", "  by: size", "tiles.by",
                re.escape("size has the value 'by', which cannot be given a tile geometry: under tiles, 'by' names "
                          "the attribute (rename the value)"))


@pytest.mark.parametrize(("written", "message"), [
    ('"#d6272"', 'expected a colour like "#d62728", got \'#d6272\''),  # quoted already: no hint of quotes
    ("#d62728", 'expected a colour like "#d62728" in quotes (an unquoted # starts a YAML comment), got nothing'),
])
def test_a_bad_colour_hints_at_quotes_only_when_they_are_missing(tmp_path, written, message):
    _bad_domain(tmp_path, 'red: "#d62728"', f"red: {written}", "  red: ", "colors.red", re.escape(message))


def test_tile_for_an_unknown_value(tmp_path):
    _bad_domain(tmp_path, "  large: {", "  huge: {", "huge", "tiles.huge", "'huge' is not a value of size")


def test_value_listed_twice(tmp_path):
    _bad_domain(
        tmp_path,
        "[small, large]",
        "[small, large, small]",
        "[small, large, small]",
        "attributes.size[2]",
        "listed twice",
    )


def test_attribute_values_must_be_a_list(tmp_path):
    _bad_domain(
        tmp_path, "size: [small, large]", "size: 2", "size: 2", "attributes.size", "expected a list, got 2"
    )


def test_reserved_attribute_name(tmp_path):
    _bad_domain(
        tmp_path, "  size: [small", "  id: [1, 2]\n  size: [small", "id: [1", "attributes.id", "reserved"
    )


def test_phrase_must_be_a_permutation(tmp_path):
    _bad_domain(tmp_path, "[size, color, shape]", "[size, color]", "phrase:", "phrase", "lacks shape")
    _bad_domain(
        tmp_path,
        "[size, color, shape]",
        "[size, colour, shape]",
        "phrase:",
        "phrase[1]",
        "'colour' is not an attribute",
    )


def test_unquoted_hex_colour_is_a_comment(tmp_path):
    _bad_domain(tmp_path, 'red: "#d62728"', "red: #d62728", "red: #d", "colors.red", "in quotes")


def test_a_task_given_to_load_domain(tmp_path):
    _fails(SANDWICH, _line(_SANDWICH_TEXT, "name:"), "attributes", "this is a task file", load=load_domain)


def test_a_domain_given_to_load_task():
    _fails(BLOCKS, None, "actions", "this is a domain file")


def test_unsupported_tag(tmp_path):
    _bad_task(
        tmp_path,
        "label: top",
        "label: !!python/name:os.system top",
        "!!python",
        "actions[1].label",
        "unsupported YAML tag",
    )


@pytest.mark.parametrize(("written", "message"), [
    ("!!float abc", "!!float 'abc': not a number"),
    ("!!int 0x10", "!!int '0x10': not a whole number in decimal"),  # as 0x10 without the tag is no number
    ("!!bool on", "!!bool 'on': not true or false"),  # YAML 1.1's yes/on/off are words here, tagged or not
    ("!!null x", "!!null 'x': not null"),
])
def test_a_tagged_value_its_tag_does_not_read_is_named_at_its_line(tmp_path, written, message):
    _bad_task(tmp_path, "label: top", f"label: {written}", written, "actions[1].label", message)


def test_standard_tags_read_what_they_would_read_untagged(tmp_path):
    task = load_task(_write(tmp_path, TASK.replace("label: top", "label: !!str 1e3").replace(
        "name: tower", "name: tower\noptions: {allow_empty: !!bool false, max_iterations: !!int 12}")))
    assert task.actions[1].label == "1e3" and task.options == {"allow_empty": False, "max_iterations": 12}


# -- nothing but InputError escapes ---------------------------------------------------------------------
_FUZZ_DIR = Path(tempfile.mkdtemp(prefix="altl-taskfile-"))
_SANDWICH_TEXT = SANDWICH.read_text()
_BLOCKS_TEXT = BLOCKS.read_text()
_YAML_BITS = st.sampled_from(
    [
        "",
        " ",
        "\n",
        "  ",
        "- ",
        ": ",
        "{",
        "}",
        "[",
        "]",
        ",",
        "#",
        "&a ",
        "*a",
        "!!str ",
        "no",
        "~",
        "'",
        '"',
        "-1",
        "0",
        "1e999",
        ".nan",
        "<<: ",
        "? ",
        "|",
        "\t",
        "%",
        "\x00",
        "id: 1",
        "shape",
        "red",
        "square",
        "at: [1, 2]",
        "object: x",
    ]
)


@st.composite
def _mutated(draw, text: str) -> str:
    """``text`` with a few cuts, insertions, line duplications and line swaps."""
    for _ in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from(["cut", "insert", "duplicate", "swap"]))
        lines = text.split("\n")
        if kind == "cut":
            i = draw(st.integers(0, len(text)))
            text = text[:i] + text[i + draw(st.integers(0, 30)) :]
        elif kind == "insert":
            i = draw(st.integers(0, len(text)))
            bit = draw(st.one_of(_YAML_BITS, st.text(max_size=8)))
            text = text[:i] + bit + text[i:]
        elif kind == "duplicate":
            i = draw(st.integers(0, len(lines) - 1))
            text = "\n".join(lines[: i + 1] + lines[i:])
        else:
            i, j = draw(st.integers(0, len(lines) - 1)), draw(st.integers(0, len(lines) - 1))
            lines[i], lines[j] = lines[j], lines[i]
            text = "\n".join(lines)
    return text


def _only_input_errors(text: str | bytes, name: str) -> None:
    path = _FUZZ_DIR / name
    (_FUZZ_DIR / "domains").mkdir(exist_ok=True)
    (_FUZZ_DIR / "domains" / "blocks.yaml").write_text(_BLOCKS_TEXT)
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text, encoding="utf-8", errors="surrogatepass")
    for load in (load_task, load_domain, load_any):
        try:
            load(path)
        except InputError as error:
            assert error.where and error.message


_FUZZ = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@_FUZZ
@given(_mutated(_SANDWICH_TEXT))
def test_mutated_sandwich_raises_only_input_errors(text):
    _only_input_errors(text, "sandwich.yaml")


@_FUZZ
@given(_mutated(_BLOCKS_TEXT))
def test_mutated_domain_raises_only_input_errors(text):
    _only_input_errors(text, "blocks.yaml")


@_FUZZ
@given(
    st.one_of(st.text(max_size=200), st.binary(max_size=200), st.lists(_YAML_BITS, max_size=30).map("".join))
)
def test_random_text_raises_only_input_errors(text):
    _only_input_errors(text, "random.yaml")
