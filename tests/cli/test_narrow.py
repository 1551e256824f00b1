"""Terminals narrower (and wider) than 80 columns, as in a split pane: through the real command line.

At any width a table keeps the columns that tell its rows apart, and no value is cut or broken
inside: a query wraps only between its parts, a number or a placement not at all, and what does not
fit moves to a further table keyed by the same column.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from rich.cells import cell_len
from typer.testing import CliRunner

from altl.cli.app import app

SESSIONS = Path(__file__).resolve().parents[2] / "sessions"


def _run(width: int, *args: str, drawing: bool = False) -> str:
    """The output of altl with ``args`` at ``width`` columns: every line fits, and (but in the table
    drawing, whose boxes are labelled as far as they go) nothing is cut."""
    result = CliRunner().invoke(app, list(args), env={"COLUMNS": str(width)})
    assert result.exit_code == 0, result.output
    assert all(cell_len(line) <= width for line in result.stdout.splitlines()), result.stdout
    assert drawing or "…" not in result.stdout, result.stdout
    return result.stdout


def _plain_tables(text: str) -> list[tuple[list[str], list[list[str]]]]:
    """(header, rows) of each borderless table of the summary: cells are apart by two spaces or more."""
    lines, tables = text.splitlines(), []
    for k, line in enumerate(lines):
        if line.strip() and set(line.strip()) == {"─"}:
            rows = []
            for row in lines[k + 1:]:
                if not row.strip():
                    break
                rows.append(re.split(r"\s{2,}", row.strip()))
            tables.append((re.split(r"\s{2,}", lines[k - 1].strip()), rows))
    return tables


def _boxed_tables(text: str) -> list[tuple[list[str], list[list[list[str]]]]]:
    """(header, rows) of each boxed table (Table II): each row is its cells, each cell its lines."""
    tables: list[tuple[list[str], list[list[list[str]]]]] = []
    for line in text.splitlines():
        if line.startswith("┏"):
            tables.append(([], []))
        elif line.startswith("┃"):
            tables[-1][0].append(line)
        elif line.startswith("│"):
            cells = [c.strip() for c in line.strip("│").split("│")]
            rows = tables[-1][1]
            if rows and not cells[0]:  # a cell wrapped onto this line
                for cell, part in zip(rows[-1], cells, strict=True):
                    if part:
                        cell.append(part)
            else:
                rows.append([[c] if c else [] for c in cells])
    out = []
    for head_lines, rows in tables:
        parts = [[c.strip() for c in h.strip("┃").split("┃")] for h in head_lines]
        out.append(([" ".join(p for p in col if p) for col in zip(*parts, strict=True)], rows))
    return out


def _column(tables, name: str) -> dict[str, list[str]]:
    """Each row's cell of the column ``name`` (its lines), by the row's first cell, in whichever table has it."""
    for header, rows in tables:
        if name in header:
            k = header.index(name)
            return {" ".join(r[0]): r[k] for r in rows}
    raise AssertionError(f"no column {name}")


# the committed coffee session (the paper's own path), as Table II gives it
COFFEE = {
    "AL 1": ("coffee", "<Feature, obj 2, shape: triangle>", "Yes", "0.9183 (9)", "yes (-2,28)"),
    "AL 2": ("coffee", "<Feature, obj 2, color: blue>", "Yes", "1.0000", "yes (-1,28)"),
    "AL 3": ("cup", "<Label, obj 1>", "Yes", "0.9183 (7)", "no (-10,24)"),
    "AL 4": ("saucer", "<Feature, obj 1, color: green>", "No", "0.9183 (4)", "yes (-1,22)"),
}
# the lines a query may be broken into: between its parts, never inside one (obj and its id, a feature
# and its value, conf. and the confidence)
BREAKS = re.compile(r"^(NONE|<Feature,|(obj|Obj ID) \d+,|\w+: \w+>|<Label, (obj|Obj ID) \d+>|<Demo,|"
                    r"(conf\.|confidence) [\d.]+>)( |$)")


def _whole_parts(line: str) -> bool:
    while line:
        found = BREAKS.match(line)
        if not found:
            return False
        line = line[found.end():]
    return True


@pytest.mark.parametrize("width", [40, 60, 80, 100, 160])
def test_table_two_at_any_width_keeps_every_value_whole_and_every_row_named(width):
    text = _run(width, "replay", str(SESSIONS / "paper-coffee.mcap"))
    tables = _boxed_tables(text)
    assert tables
    for header, rows in tables:  # every table starts with the iteration, and names every row
        assert header[0] in ("Iter", "Iteration")
        asked = "Demo 2*" if header[0] == "Iter" else "Demo 2 (asked)"
        assert [" ".join(r[0]) for r in rows] == ["Demo 1", asked, "AL 1", "AL 2", "AL 3", "AL 4", "AL 5"]
    compact = tables[0][0][0] == "Iter"
    names = ("Object", "Query", "Ans", "Gain (ties)", "Placed") if compact else \
        ("Object label", "Query generated", "Response", "Max info gain", "Placed: ok?")
    cells = [_column(tables, name) for name in names]
    for row, (label, query, answer, gain, placed) in COFFEE.items():
        if not compact:  # the paper's own forms
            query = query.replace("obj", "Obj ID")
            gain = {"0.9183": "0.918296", "1.0000": "1.000000"}[gain[:6]] + gain[6:]
        got = [c[row] for c in cells]
        assert got[0] == [label] and got[2] == [answer] and got[3] == [gain]
        assert " ".join(got[1]) == query and all(_whole_parts(line) for line in got[1]), got[1]
        if compact:
            assert got[4] == [placed]  # a placement is read whole, on one line
    if width >= 100:  # room for every query on one line
        assert all(len(cells[1][row]) == 1 for row in COFFEE)


def test_table_two_at_60_columns_moves_the_last_columns_to_a_second_table_keyed_by_the_iteration():
    tables = _boxed_tables(_run(60, "replay", str(SESSIONS / "paper-coffee.mcap")))
    assert [header for header, _ in tables] == [["Iter", "|V|", "Object", "Query", "Ans"],
                                                ["Iter", "Gain (ties)", "Placed"]]


def test_a_label_query_is_never_broken_at_80_columns():
    tables = _boxed_tables(_run(80, "replay", str(SESSIONS / "paper-sandwich.mcap")))
    queries = _column(tables, "Query")
    assert queries["AL 3"] == ["<Label, obj 3>"] and queries["AL 7"] == ["<Label, obj 1>"]
    assert all(_whole_parts(line) for lines in queries.values() for line in lines), queries


@pytest.mark.parametrize("width", [40, 60])
def test_the_summary_at_any_width_names_every_row_by_number_and_task_and_cuts_no_value(width):
    text = _run(width, "evaluate", "coffee", "sandwich", "--trials", "2", "--noise", "0,0.1",
                "--teacher-error", "0,0.1", "--recovery", "rebuild,verify")
    tables = _plain_tables(text)
    numbers = [str(k) for k in range(1, 17)]  # 2 tasks x 2 noises x 2 errors x 2 rules
    for header, rows in tables:
        assert header[0] == "#" and [r[0] for r in rows] == numbers  # the link between the tables, whole
        assert all(len(r) == len(header) for r in rows), (header, rows)
    head, rows = tables[0]
    assert head[:2] == ["#", "task"]
    assert [r[1] for r in rows] == ["serve-coffee"] * 8 + ["make-sandwich"] * 8
    columns = [c for header, _ in tables for c in header[1:]]
    for name in ("task", "strategy", "noise", "runs", "correct", "answers", "wrong", "sure", "label", "feature",
                 "demo", "execs", "bits", "bits/ans", "hellinger", "loc ok", "s/run"):
        assert columns.count(name) == 1, (name, columns)
    cells = {name: [r[header.index(name)] for r in rows] for header, rows in tables for name in header[1:]}
    assert all(re.fullmatch(r"\d+%", v) for v in cells["sure"] + cells["correct"] + cells["wrong"])
    assert all(re.fullmatch(r"\d+\.\d ± \d+\.\d", v) for v in cells["answers"])
    assert all(re.fullmatch(r"\d+\.\d{3}", v) for v in cells["s/run"])
    assert set(cells["noise"]) == {"0", "0 verify", "0 ε0.1", "0 verify ε0.1", "0.1 rebuild", "0.1 verify",
                                   "0.1 rebuild ε0.1", "0.1 verify ε0.1"}


def test_the_summary_at_80_columns_is_the_three_tables_it_was():
    tables = _plain_tables(_run(80, "evaluate", "coffee", "--trials", "2"))
    assert [header for header, _ in tables] == [
        ["#", "task", "strategy", "runs", "correct", "answers"],
        ["#", "sure", "label", "feature", "demo", "execs", "bits", "bits/ans", "s/run"],
        ["#", "hellinger", "loc ok"],
    ]


def _shelf(text: str) -> list[str]:
    """The rows of parked objects under the drawing: the lines between its heading and the next empty line,
    without the table lines under each row."""
    lines = text.splitlines()
    start = next(k for k, line in enumerate(lines) if line.startswith("parked beside the stack")) + 1
    rows = []
    for line in lines[start:]:
        if not line.strip():
            break
        if "▔" not in line:
            rows.append(line.rstrip())
    return rows


@pytest.mark.parametrize("width", [60, 80, 160])
def test_show_draws_the_table_at_the_terminal_s_width_and_the_shelf_as_teach_does(width, tmp_path):
    shown = _run(width, "show", "coffee", drawing=True)
    surfaces = [line.rstrip() for line in shown.splitlines() if line.startswith("▔")]
    assert len(surfaces[0]) == width  # the table top: as wide as the terminal
    shelf = _shelf(shown)
    assert sorted(chip for row in shelf for chip in re.findall(r"[/\[|][^/\[\]|\\]+[\\\]|]", row)) == [
        "/2 small blue triangle\\", "[1 small green square]", "|3 large red rectangle|"]  # every object whole
    taught = CliRunner().invoke(app, ["teach", "coffee", "--out", str(tmp_path / "s.mcap")], input="q\n",
                                env={"COLUMNS": str(width)})
    assert taught.exit_code == 0, taught.output
    assert _shelf(taught.stdout) == shelf  # the two commands lay the scene out alike
    truth = _boxed_tables(shown.split("actions in execution order")[1])
    assert _column(truth, "location mean (x, z) cm")["3"] == ["(0, 29.4)"]  # a point whole
    assert _column(truth, "criteria (ground truth)")["3"] in (["color: blue, shape: triangle"],
                                                              ["color: blue,", "shape: triangle"])


@pytest.mark.parametrize("width", [60, 70, 80])
@pytest.mark.parametrize("answers", ["y\n" * 40, "q\n"], ids=["learned", "quit"])
def test_what_the_robot_learned_keeps_its_headings_and_values_whole(tmp_path, width, answers):
    result = CliRunner().invoke(app, ["teach", "--out", str(tmp_path / "s.mcap")], input="\n" * 8 + answers,
                                env={"COLUMNS": str(width)})
    assert result.exit_code == 0, result.output
    learned = result.stdout.split("What the robot learned")[1]
    learned = learned[:learned.index("\n", learned.rindex("┘"))]
    assert all(cell_len(line) <= width for line in learned.splitlines()) and "…" not in learned, learned
    tables = _boxed_tables(learned)
    assert all(header[0] == "#" for header, _ in tables)
    headings = [h for header, _ in tables for h in header if h != "#"]
    assert headings == ["action", "criteria", "sure", "hypotheses left", "location mean (x, z) cm"]
    means = _column(tables, "location mean (x, z) cm")
    assert list(means) == ["1", "2", "3", "4"]
    assert all(len(lines) == 1 and re.fullmatch(r"\(-?\d+\.\d, -?\d+\.\d\)", lines[0]) for lines in means.values())
    features = re.compile(r"\w+: \w+(,| \|)?( \w+: \w+(,| \|)?)*")  # each feature with its value on one line
    assert all(features.fullmatch(line) for lines in _column(tables, "criteria").values() for line in lines), tables


@pytest.mark.parametrize("width", [40, 60])
def test_validate_keeps_every_column_of_its_stack_moving_those_that_do_not_fit(width):
    # rich alone narrowed the action, object and distance columns to nothing at 40 columns
    text = _run(width, "validate", "tasks/sandwich.yaml")
    headings = " ".join(" ".join(header) for header, _ in _boxed_tables(text))
    for heading in ("action", "object", "expected (x, z)", "settled (x, z)", "distance"):
        assert heading in headings, text
    cells = {" ".join(cell) for _, rows in _boxed_tables(text) for row in rows for cell in row}
    assert {"meat", "small red circle", "(0.00, 29.40)", "0.00"} <= cells, text
