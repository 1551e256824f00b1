"""What a person at ``altl teach`` sees on a screen of a given size, and the steps it refuses or picks.

``LINES`` and ``COLUMNS`` give the screen's size as a terminal would (rich reads both); each test
reads what ``altl teach`` printed, and the session file it wrote, back.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from rich.cells import cell_len
from typer.testing import CliRunner

from altl.cli.app import app
from altl.files.sessionfile import read_session

runner = CliRunner()
DEMOS = "\n" * 8  # Enter for every step of the task file's two demonstrations
TILE = "█▓"
LONE = re.compile(r"(circle\)|triangle\\|rectangle\||square\])")  # the end of a chip, alone on its line


def _teach(tmp_path: Path, answers: str, *args: str, columns: int = 80, lines: int | None = 24):
    out = tmp_path / "s.mcap"
    env = {"COLUMNS": str(columns), **({"LINES": str(lines)} if lines else {})}
    result = runner.invoke(app, ["teach", *args, "--out", str(out)], input=answers, env=env)
    assert result.exit_code == 0, result.output
    return result.stdout.splitlines(), out


def _prompt_end(lines: list[str], start: int) -> int:
    """The line a yes/no prompt that begins at ``start`` ends on (a long question wraps)."""
    return next(k for k in range(start, len(lines)) if "[y/n/?/u/q]" in lines[k])


def _drawing_start(lines: list[str], end: int) -> int:
    """The first line of the drawing shown before line ``end``: the line after the prompt before it."""
    before = max(k for k in range(end) if re.search(r"\[y/n/\?/u/q\]|^  \d+/\d+ .*: ", lines[k]))
    return before + 1


# -- the drawing fits the screen -----------------------------------------------------------------------

def test_at_80x24_the_tile_asked_about_and_its_marker_are_on_the_screen_with_the_question(tmp_path):
    lines, _ = _teach(tmp_path, DEMOS + "y\nq\n")
    ask = next(k for k, line in enumerate(lines) if line.startswith("Can object 4 (large green rectangle) go here"))
    end = _prompt_end(lines, ask)
    start = _drawing_start(lines, ask)
    assert end - start + 1 <= 24  # the drawing and the question it is shown for fit the screen
    view = lines[start:next(k for k in range(start, end) if lines[k].startswith("▔"))]
    assert "▼ here: the placement it asks about" in view[0]  # the marker on the drawing's first line ...
    top = view[1:5]  # ... over the tile it asked about: its 4 rows (a large tile, 4 cm)
    assert all(re.search(f"[{TILE}]{{10}}", line) for line in top) and "4" in "".join(top)
    assert view[0].index("▼") in range(min(line.index(line.strip()[0]) for line in top),
                                       max(len(line.rstrip()) for line in top))


def test_at_80x24_every_step_of_a_lunch_demonstration_fits_with_its_prompt_and_no_chip_is_wrapped_alone(tmp_path):
    lines, _ = _teach(tmp_path, "7\n10\n5\n?\nq\n", "lunch")
    prompts = [k for k, line in enumerate(lines) if re.match(r"  [1-4]/4 ", line)]
    assert len(prompts) == 5  # the four steps, and the fourth again after ?
    first = next(k for k, line in enumerate(lines) if "▼ assembly spot (empty)" in line)
    assert prompts[0] - first + 1 <= 24  # the empty table, its parked objects and what follows, to the prompt
    for k in prompts[1:4]:  # after each step: the table as it stands, to the next prompt
        assert k - _drawing_start(lines, k) + 1 <= 24, "\n".join(lines[_drawing_start(lines, k):k + 1])
    # the shelf's heading ("parked beside the stack (pick by id…"), not a line of the step help
    shelf = [line for line in lines if line.startswith("parked beside the stack (")]
    # twelve objects of twelve values: one paragraph where it fits (after the first step), else ids alone
    assert len(shelf) == 4 and sum("? describes them" in line for line in shelf) == 3
    assert not any(LONE.fullmatch(line.strip()) for line in lines)  # no lone `triangle\`
    described = " ".join(" ".join(lines[prompts[3]:prompts[4]]).split())  # ? at a step describes them
    assert "Parked beside the stack: 1 " in described and "; 12 " in described


def test_without_a_height_the_lunch_shelf_is_one_paragraph_on_one_table_line(tmp_path):
    lines, _ = _teach(tmp_path, "q\n", "lunch", lines=None)  # not a terminal: nothing to fit
    start = next(k for k, line in enumerate(lines) if line.startswith("parked beside the stack"))
    end = next(k for k in range(start, len(lines)) if lines[k].startswith("▔"))
    assert end - start - 1 <= 14  # twelve chips of 12 values packed as words, not a row and a table line each
    assert not any(LONE.fullmatch(line.strip()) for line in lines[start:end])
    assert all(cell_len(line) <= 80 for line in lines[start:end + 1])


@pytest.mark.parametrize("columns", [100, 200])
def test_teach_draws_the_table_at_the_terminal_s_width(tmp_path, columns):
    lines, _ = _teach(tmp_path, "\nq\n", columns=columns, lines=None)
    views = [k for k, line in enumerate(lines) if "▼" in line]
    surfaces = [next(line for line in lines[k:] if line.startswith("▔")) for k in views]
    assert len(surfaces) == 2 and {cell_len(s) for s in surfaces} == {columns}  # the empty table, the first step
    assert any("large blue rectangle" in line and "█" in line for line in lines)  # its label whole in its box


# -- the marker says what it marks ---------------------------------------------------------------------

def test_the_marker_says_what_it_marks_each_time(tmp_path):
    lines, _ = _teach(tmp_path, "1 @ -50\nq\n")
    assert any(line.strip() == "▼ assembly spot (empty)" for line in lines)
    marked = next(line for line in lines if "▼" in line and "assembly spot" not in line)
    assert "▼ just placed for bread (bottom)" in marked
    assert marked.index("▼") < 10  # over the tile at the far left


# -- steps refused, steps picked -----------------------------------------------------------------------

def test_a_step_that_would_overlap_the_parked_objects_is_refused_and_asked_again(tmp_path):
    lines, out = _teach(tmp_path, "\n3 @ 31\n3 @ -31\n\n\nq\n")
    said = " ".join(" ".join(lines).split())
    assert ("at 31 cm the small yellow circle (8 cm wide) would overlap the objects parked from 30 cm to 72 cm: put "
            "it at 26 cm or further left.") in said
    assert "Try e.g." not in said  # the object was fine: the message says where it can go, no other object
    assert said.count("2/4 cheese") == 2  # asked again
    steps = read_session(out).by_topic("/altl/demonstration")[0]["steps"]
    assert [s["commanded"][0] for s in steps] == [0.0, -31.0, 0.0, 0.0]  # no step at 31 cm
    def span(entity: dict) -> tuple[float, float]:  # metres
        cube = entity["cubes"][0]
        x, half = cube["pose"]["position"]["x"], cube["size"]["x"] / 2
        return x - half, x + half

    for message in read_session(out).by_topic("/altl/table"):  # the table as each step left it
        placed = [span(e) for e in message["entities"] if e["id"].startswith("placed-")]
        parked = [span(e) for e in message["entities"] if e["id"].startswith("parked-")]
        assert placed and len(parked) == 4
        assert all(b <= c or a >= d for a, b in placed for c, d in parked)  # no tile overlaps a parked object


def test_a_description_or_an_offer_one_parked_object_fits_picks_that_object(tmp_path):
    # demonstration 1: Enter for each (its third step, small red circle, is object 2); demonstration 2:
    # object 4 described in another order, then Enter for the rest
    lines, out = _teach(tmp_path, "\n" * 4 + "green large rectangle\n" + "\n" * 3 + "q\n", lines=None)
    demos = read_session(out).by_topic("/altl/demonstration")
    ids = [[s["object"].get("id") for s in d["steps"]] for d in demos]
    assert ids == [[None, None, 2, None], [4, None, None, None]]
    assert any("3/4 meat [2 small red circle]:" in line for line in lines)  # the offer names the object it takes


# -- the robot's words ---------------------------------------------------------------------------------

def test_the_request_for_a_second_demonstration_says_why(tmp_path):
    lines, _ = _teach(tmp_path, "\n" * 4 + "q\n", lines=None)
    said = " ".join(" ".join(lines).split())
    assert ("Please show me the whole task (demonstration 2). I am not sure which object goes with which action: "
            "the best pairing I can make is only 57% likely, and I need 70% (confidence_threshold). One object per "
            "action") in said


def test_a_word_that_is_no_answer_is_told_the_answers_without_brackets_in_brackets(tmp_path):
    lines, _ = _teach(tmp_path, DEMOS + "x\nq\n", lines=None)
    said = " ".join(" ".join(lines).split())
    told = re.search(r"Please answer y or n[^.]*\.", said)
    assert told and told[0] == ("Please answer y or n: y = yes, n = no, ? = explain, u = undo the last answer, "
                                "q = quit (the session is saved).")


def test_what_the_robot_learned_says_how_sure_it_is_of_every_action(tmp_path):
    lines, _ = _teach(tmp_path, "\n" * 4 + "q\n", lines=None, columns=120)  # one demonstration
    rows = [line for line in lines if re.match(r"│ [1-4] ", line)]
    assert len(rows) == 4
    sure = [[c.strip() for c in row.split("│")][4] for row in rows]
    assert sure == ["14.3%"] * 4  # 7 hypotheses left for each, each as likely


def test_at_80x24_the_next_demonstration_and_a_contradiction_are_asked_under_a_drawing_that_fits(tmp_path):
    # the request for a demonstration (six lines) and a contradiction's question (three) pushed the
    # top of the drawing above them off the screen
    lines, _ = _teach(tmp_path, "\n" * 8 + "2\n3\n2\n1\nn\nq\n", "--demos", "3")
    second = next(k for k, line in enumerate(lines) if "(demonstration 2)" in line)
    first_step = next(k for k in range(second, len(lines)) if lines[k].startswith("  1/4 "))
    start = max(k for k in range(second) if "▼ assembly spot (empty)" in lines[k])  # the table, cleared
    assert start > max(k for k in range(second) if lines[k].startswith("  4/4 "))  # drawn after the last step
    assert first_step - start + 1 <= 24
    keep = next(k for k, line in enumerate(lines) if "Keep the new one?" in line)
    top = max(k for k in range(keep) if "▼" in lines[k])  # the demonstration drawn again, marker and all
    assert lines[top:keep].count("") <= 2 and keep - top + 1 <= 24
    assert any("A contradiction:" in line for line in lines[top:keep])
