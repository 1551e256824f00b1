"""Hostile task and domain files: refused quickly, with one located line, never a hang or a crash."""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from altl.cli.app import app
from altl.errors import InputError
from altl.files.taskfile import bundled_tasks_dir, load_domain, load_task

TASKS = bundled_tasks_dir()
BENCHMARKS = Path(__file__).resolve().parents[2] / "benchmarks"
SANDWICH = (TASKS / "sandwich.yaml").read_text()
BLOCKS = (TASKS / "domains" / "blocks.yaml").read_text()


def _task(tmp_path: Path, text: str, domain: str = BLOCKS) -> Path:
    (tmp_path / "domains").mkdir(exist_ok=True)
    (tmp_path / "domains" / "blocks.yaml").write_text(domain)
    path = tmp_path / "task.yaml"
    path.write_text(text)
    return path


def _error(load, path: Path) -> InputError:
    with pytest.raises(InputError) as info:
        load(path)
    assert "\n" not in str(info.value) and len(str(info.value)) < 1000
    return info.value


def test_an_alias_bomb_in_options_is_refused_where_it_expands(tmp_path):
    levels = ["a: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]"]
    levels += [f"{c}: &{c} [{', '.join(['*' + p] * 10)}]" for p, c in zip("abcdefgh", "bcdefghi", strict=True)]
    text = SANDWICH + "options:\n" + "".join(f"  {line}\n" for line in levels)
    error = _error(load_task, _task(tmp_path, text))
    assert "more than 100,000 values once aliases are expanded" in error.message
    line = int(error.where.split(":")[1])
    assert text.splitlines()[line - 1].lstrip().startswith("e:")  # the level that passes 10^5 values
    assert error.field == "options.e"


def test_an_alias_inside_itself_is_named_where_it_starts(tmp_path):
    error = _error(load_task, _task(tmp_path, SANDWICH + "options: {x: &a [1, *a]}\n"))
    assert "an alias inside itself" in error.message and error.field == "options.x"


def test_deep_nesting_names_its_line(tmp_path):
    text = SANDWICH + "options:\n  x: " + "[" * 5000 + "]" * 5000 + "\n"
    error = _error(load_task, _task(tmp_path, text))
    assert error.message == "invalid YAML: nested more than 40 deep"
    assert error.where.startswith(f"{tmp_path / 'task.yaml'}:{text.count(chr(10))}:")


@pytest.mark.parametrize("digits", [400, 5000])
def test_a_huge_whole_number_option_states_the_bound(tmp_path, digits):
    error = _error(load_task, _task(tmp_path, SANDWICH + f"options: {{max_iterations: {'9' * digits}}}\n"))
    assert error.field == "options.max_iterations"
    assert error.message.startswith("must be at most 10000, got 999" if digits == 400 else "expected a whole number")
    assert error.message.endswith("…") and len(error.message) < 120


def test_a_huge_set_value_is_one_line_exit_2():
    result = CliRunner().invoke(app, ["evaluate", "sandwich", "--set", "scene_objects=" + "9" * 400])
    assert result.exit_code == 2
    assert [line for line in result.output.splitlines() if line.strip()] == [
        "altl: error: --set scene_objects: must be at most 10000, got " + "9" * 79 + "…"]


def test_a_tile_1e308_cm_thick_is_refused_at_its_line(tmp_path):
    domain = BLOCKS.replace("thickness: 3.0", "thickness: 1e308")
    path = _task(tmp_path, SANDWICH, domain)
    error = _error(load_task, path)
    assert error.field == "tiles.small.thickness" and error.message == "must be between 0.1 and 100, got 1e308"
    assert error.where.startswith(str(tmp_path / "domains" / "blocks.yaml") + ":")
    result = subprocess.run([sys.executable, "-m", "altl", "evaluate", str(path), "--trials", "1"],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 2 and "tiles.small.thickness" in result.stderr + result.stdout


@pytest.mark.parametrize(("old", "new", "field", "message"), [
    ("mean: [0.0, 22.96]", "mean: [0.0, 2.3e5]", "actions[0].expectations.mean[1]", "between -1000 and 1000"),
    ("std: [5.0, 2.0]", "std: [500, 2.0]", "actions[0].expectations.std[0]", "above 0.01 and at most 100"),
    ("std: [5.0, 2.0]", "std: [1e-300, 2.0]", "actions[0].expectations.std[0]", "above 0.01 and at most 100"),
    ("options:", "options:\n  accept_radius: .inf\n", "options.accept_radius", "must be a finite number"),
])
def test_magnitudes_are_checked_with_a_location(tmp_path, old, new, field, message):
    text = SANDWICH + "options: {}\n" if old == "options:" else SANDWICH
    text = text.replace("options: {}", new) if old == "options:" else text.replace(old, new, 1)
    error = _error(load_task, _task(tmp_path, text))
    assert error.field == field and message in error.message and error.where.count(":") == 2


def test_the_surface_is_bounded(tmp_path):
    path = tmp_path / "d.yaml"
    path.write_text(BLOCKS.replace("surface: 21.0", "surface: -1e9"))
    assert _error(load_domain, path).field == "table.surface"


def test_a_long_value_is_quoted_briefly(tmp_path):
    error = _error(load_task, _task(tmp_path, SANDWICH.replace("criteria: {shape: rectangle}",
                                                               "criteria: {shape: " + "x" * 10_000 + "}", 1)))
    assert error.field == "actions[0].criteria.shape" and "…" in error.message and len(error.message) < 200
    error = _error(load_task, _task(tmp_path, SANDWICH + "? " + "y" * 10_000 + "\n: 1\n"))
    assert error.message.startswith("unknown key") and len(error.field) <= 80


def test_a_fifo_is_refused_without_blocking(tmp_path):
    fifo = tmp_path / "task.yaml"
    os.mkfifo(fifo)
    code = f"from altl.files.taskfile import load_task\nload_task({str(fifo)!r})"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=30)
    assert "cannot read the file: a FIFO" in result.stderr
    with pytest.raises(InputError, match="cannot read the file: a FIFO"):
        load_domain(fifo)


def test_a_device_is_not_read(tmp_path):
    error = _error(load_task, Path("/dev/zero"))
    assert error.message == "cannot read the file: a device"


def test_a_file_over_one_mebibyte_is_refused(tmp_path):
    path = _task(tmp_path, SANDWICH + "#" + "x" * (1 << 20) + "\n")
    assert _error(load_task, path).message == "cannot read the file: larger than 1 MiB"
    assert load_task(_task(tmp_path, SANDWICH + "#" + "x" * 1000 + "\n")).name == "make-sandwich"


def test_a_folder_is_named_as_such(tmp_path):
    assert _error(load_task, tmp_path).message == "cannot read the file: a folder"


def test_a_sample_of_the_fuzzer_gives_only_short_input_errors(tmp_path):
    spec = importlib.util.spec_from_file_location("fuzz_taskfiles", BENCHMARKS / "fuzz_taskfiles.py")
    fuzz = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(fuzz)
    counts, _slowest = fuzz.run(200, seed=1, folder=tmp_path)  # raises on anything but a short InputError
    assert sum(counts.values()) == 200 and counts["task: input error"] > 0 and counts["domain: input error"] > 0


@pytest.mark.parametrize("name", ['"a\\x1b[2Jb"', '"two\\nlines"', '"tab\\there"', '"nul\\x00"'])
def test_a_control_character_in_a_name_is_refused_at_its_line(tmp_path, name):
    text = SANDWICH.replace("name: make-sandwich", f"name: {name}")
    error = _error(load_task, _task(tmp_path, text))
    assert error.field == "name" and error.message.startswith("must not hold a control character")
    assert "\x1b" not in str(error) and "\x00" not in str(error)


def test_more_attributes_than_the_learner_holds_are_refused_as_the_domain_loads(tmp_path):
    attributes = "".join(f"  a{i}: [x{i}, y{i}]\n" for i in range(25))
    path = tmp_path / "wide.yaml"
    path.write_text(f"name: wide\nattributes:\n{attributes}tiles: {{by: a0, x0: {{width: 8, thickness: 3}}, "
                    "y0: {width: 8, thickness: 3}}\ntable: {surface: 21}\n")
    error = _error(load_domain, path)
    assert error.field == "attributes" and error.message.startswith("at most 24 attributes are supported")
    assert error.where == f"{path}:3:3"
    path.write_text(path.read_text().replace("  a24: [x24, y24]\n", ""))
    assert len(load_domain(path).names) == 24


def test_a_domain_that_is_a_folder_or_a_fifo_says_what_it_is(tmp_path):
    (tmp_path / "folder").mkdir()
    os.mkfifo(tmp_path / "pipe.yaml")
    for given, said in (("folder", "cannot read the file: a folder"), ("pipe.yaml", "cannot read the file: a FIFO"),
                        ("missing.yaml", "domain file not found")):
        path = tmp_path / "task.yaml"
        path.write_text(SANDWICH.replace("domain: domains/blocks.yaml", f"domain: {given}"))
        assert said in str(_error(load_task, path))


@pytest.mark.parametrize(("given", "said"), [
    (".", "domain: {}: cannot read the file: a folder"),
    ("pipe.yaml", "domain: {}: cannot read the file: a FIFO"),
    ("loop.yaml", "domain: the domain file is a loop of symbolic links: {}"),
    ("dangling.yaml", "domain: domain file not found: {} is a link to nowhere.yaml, which does not exist"),
    ("missing.yaml", "domain: domain file not found: {}"),
])
def test_a_domain_that_cannot_be_read_is_named_at_the_task_files_domain_line(tmp_path, given, said):
    # `domain: .` said only `.: cannot read the file: a folder`, without the task file; a link loop said "not found"
    os.mkfifo(tmp_path / "pipe.yaml")
    (tmp_path / "loop.yaml").symlink_to("loop.yaml")
    (tmp_path / "dangling.yaml").symlink_to("nowhere.yaml")
    task = tmp_path / "task.yaml"
    task.write_text(SANDWICH.replace("domain: domains/blocks.yaml", f"domain: {given}"))
    line = next(n for n, text in enumerate(task.read_text().splitlines(), start=1) if text.startswith("domain:"))
    result = CliRunner().invoke(app, ["validate", str(task)])
    assert result.exit_code == 2
    assert result.output == f"altl: error: {task}:{line}:9: {said.format(tmp_path / given)}\n"


@pytest.mark.parametrize(("given", "said"), [("''", "TASK: no task given"), ("FIFO", "cannot read the file: a FIFO")])
def test_a_task_argument_that_is_no_file_says_what_it_is(tmp_path, given, said):
    fifo = tmp_path / "task.yaml"
    os.mkfifo(fifo)
    arg = "" if given == "''" else str(fifo)
    for command in ("show", "evaluate", "validate"):
        result = CliRunner().invoke(app, [command, arg])
        assert result.exit_code == 2 and said in result.output, (command, result.output)


def test_a_scene_object_with_a_point_is_told_where_at_belongs(tmp_path):
    parked = "    - {id: 9, size: small, color: red, shape: circle, at: [0, 1]}\n"
    text = SANDWICH.replace("    - {id: 1,", parked + "    - {id: 1,", 1)
    error = _error(load_task, _task(tmp_path, text))
    assert error.field == "scenes.paper[0].at" and error.message.startswith("only a demonstration step has 'at'")


def test_an_attribute_named_twice_in_the_phrase_says_so(tmp_path):
    path = tmp_path / "d.yaml"
    path.write_text(BLOCKS.replace("phrase: [size, color, shape]", "phrase: [size, color, shape, shape]"))
    error = _error(load_domain, path)
    assert (error.field, error.message) == ("phrase[3]", "'shape' is named twice")


def test_an_unquoted_colour_in_flow_style_says_it_is_a_comment_where_it_is(tmp_path):
    # the # turns the rest of the line into a comment, so the mapping is never closed: PyYAML itself
    # points past the end of the file
    domain = tmp_path / "col.yaml"
    domain.write_text("name: d\nattributes:\n  color: [red, blue]\ntiles:\n  by: color\n"
                      "  red: {width: 8.0, thickness: 3.0}\n  blue: {width: 12.0, thickness: 4.0}\n"
                      'table: {surface: 21.0}\ncolors: {red: #ff0000, blue: "#0000ff"}\n')
    result = CliRunner().invoke(app, ["validate", str(domain)])
    assert result.exit_code == 2
    assert result.output.strip() == (f"altl: error: {domain}:9:15: invalid YAML: an unquoted # inside {{ }} or [ ] "
                                     'starts a YAML comment, so the rest of the line is not read; quote it: "#ff0000"')
    # a comment inside a flow mapping that is not the mistake is left alone: the error is PyYAML's own
    domain.write_text(domain.read_text().replace('colors: {red: #ff0000, blue: "#0000ff"}',
                                                 'colors: {\n  red: "#ff0000", # the red, bright\n  blue: x: y\n}'))
    result = CliRunner().invoke(app, ["validate", str(domain)])
    assert result.exit_code == 2 and f"{domain}:11:" in result.output and "comment" not in result.output


def test_null_is_the_word_as_a_key_and_said_so_as_a_value(tmp_path):
    # every key is its text, so an attribute may be called null; as a value null (or ~) is YAML's
    # nothing, and the message says to quote it, as for true
    domain = tmp_path / "nul.yaml"
    text = ('name: d\nattributes:\n  null: [a, b]\ntiles:\n  by: "null"\n  a: {width: 8.0, thickness: 3.0}\n'
            "  b: {width: 12.0, thickness: 4.0}\ntable: {surface: 21.0}\nphrase: [PHRASE]\n")
    for written in ("null", "~"):
        domain.write_text(text.replace("PHRASE", written))
        result = CliRunner().invoke(app, ["validate", str(domain)])
        assert result.exit_code == 2
        assert result.output.strip() == (f"altl: error: {domain}:9:10: phrase[0]: expected a string, got {written} "
                                         "(quote it to mean the word)")
    domain.write_text(text.replace("PHRASE", '"null"'))
    result = CliRunner().invoke(app, ["validate", str(domain)])
    assert result.exit_code == 0 and "attributes: null (2)" in result.output, result.output
    domain.write_text(text.replace("[PHRASE]", ""))  # left out, it is nothing still, as before
    said = CliRunner().invoke(app, ["validate", str(domain)]).output
    assert "phrase: expected a list, got nothing" in said and "quote" not in said, said


def test_a_whole_number_tagged_float_is_a_number_and_untagged_017_stays_text(tmp_path):
    # "!!float 1" was refused as "not a number", though YAML 1.2 reads it as 1.0
    from altl.files.yamlnodes import YamlDoc

    data = YamlDoc(tmp_path / "x.yaml").load("a: !!float 1\nb: !!float -017\nc: 017\nd: 1\n").data
    assert data == {"a": 1.0, "b": -17.0, "c": "017", "d": 1}
    assert [type(v).__name__ for v in data.values()] == ["WrittenFloat", "WrittenFloat", "str", "WrittenInt"]
