"""What a user sees in the terminal: the table drawing, Table II and the evaluation summary."""

from __future__ import annotations

import io
import re
from pathlib import Path

import pytest
from rich.cells import cell_len
from rich.console import Console

from altl.cli.render import draw_table, learned_table, summary_table, table_two
from altl.evaluation.summary import summarize
from altl.sessions.replay import replay
from altl.sessions.runjson import run_json
from altl.world.table import Table, TileState

SESSIONS = Path(__file__).resolve().parents[2] / "sessions"
TILE = "█▓"  # tiles alternate these two blocks, so that neighbours stay apart without colour


def _render(renderable, width: int, color_system: str | None = None) -> str:
    console = Console(file=io.StringIO(), width=width, color_system=color_system, legacy_windows=False)
    console.print(renderable)
    return console.file.getvalue()


def _fits(text: str, width: int) -> bool:
    return all(cell_len(line) <= width for line in text.splitlines())


def _flat(text: str) -> str:
    """The text with every run of whitespace (line breaks included) made one space."""
    return " ".join(text.split())


# -- the table drawing ---------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def stack(sandwich):
    """The paper's scene parked, and a sandwich stacked on the real table: 4, an id-less small
    yellow circle, 2 and 1, each dropped onto the one below."""
    scene = sandwich.scenes["paper"]
    by_id = {o.id: o for o in scene}
    table = Table(sandwich.domain, scene)
    for obj in (by_id[4], sandwich.domain.parse_object("small yellow circle"), by_id[2], by_id[1]):
        table.place(obj, (0.0, 40.0))
    return table


def _surface(text: str) -> str:
    """The first table line: the surface under the side view."""
    return next(line for line in text.splitlines() if "▔" in line)


@pytest.mark.parametrize("width", [80, 120])
def test_the_drawing_fits_the_terminal_and_the_view_is_40_cm(sandwich, stack, width):
    text = _render(draw_table(sandwich.domain, stack.tiles(), stack.parked), width)
    assert _fits(text, width)
    assert _surface(text) == "▔" * 80  # 40 cm of table at half a centimetre a column


@pytest.mark.parametrize("width", [80, 120])
def test_every_placed_tile_shows_its_id_inside_its_box_and_the_caption_names_it_whole(sandwich, stack, width):
    text = _render(draw_table(sandwich.domain, stack.tiles(), stack.parked, caption="your demonstration"), width)
    view = text[: text.index("▔")]
    labels = [line for line in view.splitlines() if re.search(f"[{TILE}()][^{TILE}]+[{TILE}()]", line)]
    assert len(labels) == 4  # one label row per tile, bottom (4) last
    for line, tile_id in zip(labels, ("1", "2", None, "4"), strict=True):
        if tile_id is not None:  # "4 large green rectangle" does not fit 12 cm: the id alone
            assert re.search(f"[{TILE}()] *{tile_id} *[{TILE}()]", line), line
    assert "small yellow circle" not in view  # an object without an id is too long for its box ...
    assert re.search(r"\(small[^()]*…\)", labels[2])  # ... so it is cut, and the cut is marked
    assert ("your demonstration, bottom first: 4 large green rectangle, small yellow circle, "
            "2 small red circle, 1 small blue rectangle") in _flat(text)  # ... and named whole below


def test_a_wide_enough_drawing_shows_every_label_whole(sandwich, stack):
    text = _render(draw_table(sandwich.domain, stack.tiles(), stack.parked, cm_per_col=0.25), 200)
    view = text[: text.index("▔")]
    for label in ("1 small blue rectangle", "2 small red circle", "small yellow circle", "4 large green rectangle"):
        assert label in view


@pytest.mark.parametrize("width", [80, 120])
def test_the_parked_objects_are_drawn_on_a_table_line_with_their_shapes(sandwich, stack, width):
    text = _render(draw_table(sandwich.domain, stack.tiles(), stack.parked), width)
    assert _fits(text, width)
    parked = text[text.index("parked beside the stack"):]
    chips = _flat(parked.replace("▔", ""))
    assert ("|1 small blue rectangle| (2 small red circle) (3 small yellow circle) "
            "|4 large green rectangle|") in chips
    lines = parked.splitlines()
    for k, line in enumerate(lines):  # every row of objects stands on a table line as long as the row
        if "|" in line or "(" in line and "pick" not in line:
            assert lines[k + 1] == "▔" * len(line.rstrip()), (line, lines[k + 1])


def test_shapes_are_marked_at_the_ends_of_a_tile(sandwich):
    red_circle, blue_rectangle = sandwich.scenes["paper"][1], sandwich.scenes["paper"][0]
    triangle = sandwich.domain.parse_object("small yellow triangle")
    for obj, left, right in ((red_circle, "(", ")"), (triangle, "/", "\\")):
        lines = _render(draw_table(sandwich.domain, [TileState(obj, 0.0, 22.5, 0.0, 8.0, 3.0)]), 80).splitlines()
        rows = [line.strip() for line in lines[: lines.index("▔" * 80)] if line.strip()]
        assert len(rows) == 3 and all(r[0] == left and r[-1] == right for r in rows), rows  # 3 cm high
    lines = _render(draw_table(sandwich.domain, [TileState(blue_rectangle, 0.0, 22.5, 0.0, 8.0, 3.0)]), 80)
    assert [r.strip()[0] for r in lines.splitlines() if "█" in r] == ["█"] * 3  # plain ends


def test_a_tile_beyond_20_cm_widens_the_view_and_one_beyond_60_is_an_arrow(sandwich):
    blue = sandwich.scenes["paper"][0]
    wide = _render(draw_table(sandwich.domain, [TileState(blue, 35.0, 22.5, 0.0, 8.0, 3.0)]), 80)
    assert _surface(wide) == "▔" * 80
    assert "x from -40 to 40 cm, 1 cm a column" in wide
    right = max(line.rstrip().__len__() for line in wide.splitlines() if "█" in line)
    assert 70 <= right <= 80  # the tile's right end, 39 cm of 40, near the right edge
    far = _render(draw_table(sandwich.domain, [TileState(blue, -90.0, 22.5, 0.0, 8.0, 3.0)]), 80)
    assert "█" not in far
    assert any(line.startswith("◀") for line in far.splitlines())
    assert "off the view: 1 small blue rectangle at x = -90.0 cm ◀" in _flat(far)


def test_an_object_used_twice_in_a_stack_is_explained(sandwich):
    red = sandwich.scenes["paper"][1]
    tiles = [TileState(red, 0.0, 22.5, 0.0, 8.0, 3.0), TileState(red, 0.0, 25.5, 0.0, 8.0, 3.0)]
    text = _flat(_render(draw_table(sandwich.domain, tiles, caption="the robot's execution"), 80))
    assert "the robot's execution, bottom first: 2 small red circle, 2 small red circle" in text
    assert "object 2 used more than once: each placement takes a new copy" in text


@pytest.mark.parametrize("columns", [60, 70])
def test_a_narrow_terminal_gets_a_view_as_narrow_and_the_stack_keeps_its_proportions(sandwich, columns):
    table = Table(sandwich.domain, sandwich.scenes["paper"])
    for obj in (sandwich.scenes["paper"][3], sandwich.scenes["paper"][2]):  # large (12 cm), small (8 cm) tiles
        table.place(obj, (0.0, 40.0))
    text = _render(draw_table(sandwich.domain, table.tiles(), table.parked, columns=columns), columns)
    lines = text.splitlines()
    assert all(cell_len(line) <= columns for line in lines)  # the surface and the shelves no longer wrap
    surface = next(line for line in lines if line.startswith("▔"))
    assert cell_len(surface) == columns
    # a tile's width: its label row (its id among its blocks), from its first to its last character
    large, small = (len(next(line for line in lines if mark in line and re.search(f"[{TILE}]", line)).strip())
                    for mark in "43")
    assert large / small == pytest.approx(12 / 8, abs=0.15)  # the tiles keep their proportions
    wide = _render(draw_table(sandwich.domain, table.tiles(), table.parked, columns=200), 200)
    assert cell_len(next(line for line in wide.splitlines() if line.startswith("▔"))) == 200  # wider: as wide


def test_labels_of_wide_characters_keep_the_tile_rows_and_shelves_aligned():
    from altl.core.domain import Domain, Tile

    tea = Domain("茶", (("色", ("赤", "青")), ("形", ("丸", "角"))), "色", {"赤": Tile(12, 3), "青": Tile(12, 3)},
                 21.0, {}, ())
    objects = tuple(tea.make_object({"色": "赤", "形": "丸"}).with_id(k) for k in (1, 2))
    table = Table(tea, objects)
    table.place(objects[0], (0.0, 30.0))
    lines = _render(draw_table(tea, table.tiles(), table.parked), 80).splitlines()
    tile_rows = [line for line in lines if re.search(f"[{TILE}]", line)]
    assert len(tile_rows) == 3 and {cell_len(line) for line in tile_rows} == {80}  # the label row as wide too
    assert any("1 赤 丸" in line for line in tile_rows)
    chips = lines.index(next(line for line in lines if "|1 赤 丸| |2 赤 丸|" in line))
    assert cell_len(lines[chips + 1]) == cell_len(lines[chips])  # the shelf under the chips is as long


def test_a_shelf_longer_than_its_rows_is_drawn_as_ids(sandwich):
    shelf = Table(sandwich.domain, sandwich.scenes["paper"]).parked  # 4 objects: 2 rows at 80 columns, 4 at 30
    assert "|1 small blue rectangle|" in _render(draw_table(sandwich.domain, [], shelf, parked_rows=3), 80)
    narrow = _flat(_render(draw_table(sandwich.domain, [], shelf, columns=30, parked_rows=3), 30))
    assert "parked beside the stack (pick by id or description; ? describes them): |1| (2) (3) |4|" in narrow
    assert "small blue rectangle" not in narrow
    assert "|1 small blue rectangle|" in _render(draw_table(sandwich.domain, [], shelf, columns=30), 30)  # all rows


def test_the_highlight_marks_the_column_of_that_tile_on_the_top_row(sandwich):
    # Two flat tiles on the table top (z 21 cm): one centred at x = -10 cm, one at x = 10 cm.
    # At 0.5 cm a column from x = -20 cm, x = 10 cm is column 60.
    blue, red = sandwich.scenes["paper"][0], sandwich.scenes["paper"][1]
    tiles = [TileState(blue, -10.0, 22.5, 0.0, 8.0, 3.0), TileState(red, 10.0, 22.5, 0.0, 8.0, 3.0)]
    lines = _render(draw_table(sandwich.domain, tiles, highlight=1), 80).splitlines()
    assert lines[0].count("▼") == 1
    assert abs(lines[0].index("▼") - 60) <= 1
    assert "▼" not in "".join(lines[1:])
    unmarked = _render(draw_table(sandwich.domain, tiles), 80)
    assert "▼" not in unmarked


def test_a_tilted_tile_is_drawn_tilted(sandwich):
    # A 12 × 4 cm tile tilted by 30°: its top and bottom rows are further apart than 4 rows.
    big = sandwich.scenes["paper"][3]
    flat = _render(draw_table(sandwich.domain, [TileState(big, 0.0, 25.0, 0.0, 12.0, 4.0)]), 80)
    tilted = _render(draw_table(sandwich.domain, [TileState(big, 0.0, 25.0, 0.5236, 12.0, 4.0)]), 80)

    def rows_with_tile(text: str) -> int:
        return sum(1 for line in text.splitlines() if "█" in line)

    assert rows_with_tile(flat) == 4
    assert rows_with_tile(tilted) > 4


def test_tiles_are_drawn_in_their_domain_colour(sandwich):
    red_circle = sandwich.scenes["paper"][1]  # the domain draws red as #d62728 = rgb(214, 39, 40)
    text = _render(draw_table(sandwich.domain, [TileState(red_circle, 0.0, 22.5, 0.0, 8.0, 3.0)]), 80,
                   color_system="truecolor")
    assert "38;2;214;39;40" in text  # the block characters
    assert "48;2;214;39;40" in text  # the label's background


def test_a_label_is_black_on_a_light_tile_and_white_on_a_dark_one(sandwich):
    labels = {}
    for obj in sandwich.scenes["paper"][:3]:  # blue rectangle, red circle, yellow circle
        text = _render(draw_table(sandwich.domain, [TileState(obj, 0.0, 22.5, 0.0, 8.0, 3.0)]), 80,
                       color_system="truecolor")
        labels[sandwich.domain.describe(obj)] = set(re.findall(r"\x1b\[1;(3[07]);48;2;", text))
    assert labels == {"small blue rectangle": {"37"}, "small red circle": {"37"}, "small yellow circle": {"30"}}


def test_an_empty_table_is_the_surface_and_the_parked_objects(sandwich):
    table = Table(sandwich.domain, sandwich.scenes["paper"])
    text = _render(draw_table(sandwich.domain, table.tiles(), table.parked), 80)
    assert not re.search(f"[{TILE}]", text[: text.index("▔")])
    assert _surface(text) == "▔" * 80
    assert text.splitlines()[0].strip() == "▼ assembly spot (empty)"  # no empty rows above the surface
    assert "(3 small yellow circle)" in text and "bottom first" not in text


# -- Table II ------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def paper_run():
    """The committed sandwich session, replayed: the paper's Table II."""
    return run_json(replay(SESSIONS / "paper-sandwich.mcap").result)


def _rows(text: str) -> list[list[str]]:
    """The body rows of a rich table, with cells that wrapped onto further lines joined back."""
    rows: list[list[str]] = []
    for line in text.splitlines():
        if not line.startswith("│"):
            continue
        cells = [c.strip() for c in line.strip("│").split("│")]
        if rows and not cells[0]:
            rows[-1] = [f"{a} {b}".strip() for a, b in zip(rows[-1], cells, strict=True)]
        else:
            rows.append(cells)
    return rows


def _header(text: str) -> list[str]:
    lines = [line for line in text.splitlines() if line.startswith("┃")]
    cells = [[c.strip() for c in line.strip("┃").split("┃")] for line in lines]
    return [" ".join(p for p in parts if p) for parts in zip(*cells, strict=True)]


# (iteration, |V|, action label, response) of the paper's Table II for the sandwich
PAPER_ROWS = [
    ("AL 1", "12", "meat", "Yes"), ("AL 2", "11", "meat", "Yes"), ("AL 3", "10", "bread (top)", "No"),
    ("AL 4", "9", "bread (top)", "No"), ("AL 5", "8", "cheese", "Yes"), ("AL 6", "7", "cheese", "No"),
    ("AL 7", "6", "bread (bottom)", "Yes"),
]


def test_table_two_at_80_columns_has_short_headings_the_placements_and_fits(paper_run):
    text = _render(table_two(paper_run), 80)
    assert _fits(text, 80)
    assert "…" not in text
    assert _header(text) == ["Iter", "|V|", "Object", "Query", "Ans", "Gain (ties)", "Placed"]
    rows = _rows(text)
    assert rows[0] == ["Demo 1", "296", "", "", "", "", ""]
    assert rows[1] == ["Demo 2*", "28", "", "<Demo, conf. 0.5714>", "Yes", "n/a", ""]
    assert [(r[0], r[1], r[2], r[4]) for r in rows[2:9]] == PAPER_ROWS
    assert rows[2][3] == "<Feature, obj 2, color: red>" and rows[2][5] == "0.9183 (15)"
    assert rows[2][6] == "yes (-3,29)"  # where the queried tile settled, and the teacher's answer
    assert rows[3][5] == "1.0000"  # a single best query: no tie count
    assert rows[4][3] == "<Label, obj 3>" and rows[4][6] == "no (10,22)"
    assert rows[9] == ["AL 8", "4", "", "NONE", "", "", ""]
    assert "* asked for by the robot (a demonstration query)" in text


def test_table_two_lists_its_notes_under_the_table(paper_run):
    text = _render(table_two(paper_run, notes=["iteration 3: the teacher took the last answer back"]),
                   80)
    assert text.rstrip().splitlines()[-1].strip() == "iteration 3: the teacher took the last answer back"


def test_table_two_at_120_columns_has_the_paper_headings_and_placements(paper_run):
    text = _render(table_two(paper_run), 120)
    assert _fits(text, 120)
    assert "…" not in text
    assert _header(text) == ["Iteration", "|V|", "Action", "Object label", "Query generated", "Response",
                             "Max info gain", "Placed: ok?"]
    rows = _rows(text)
    assert rows[1][:5] == ["Demo 2 (asked)", "28", "Task", "", "<Demo, confidence 0.5714>"]
    assert [(r[0], r[1], r[3], r[5]) for r in rows[2:9]] == PAPER_ROWS
    assert rows[2][2] == "Action 3" and rows[2][4] == "<Feature, Obj ID 2, color: red>"
    assert rows[2][6] == "0.918296 (15)" and rows[2][7] == "(-3.2, 29.4) Yes"
    assert rows[4][7] == "(10.5, 22.5) No"  # the label query's object fell off the stack
    assert "make-sandwich — paper, scene paper, seed 2370, trial 0" in text


def test_table_two_in_between_has_long_headings_and_compact_placements(paper_run):
    text = _render(table_two(paper_run), 115)
    assert _fits(text, 115)
    assert _header(text)[-2:] == ["Max info gain", "Placed"]
    assert _rows(text)[2][7] == "yes (-3,29)"


# -- the evaluation summary ------------------------------------------------------------------------------

def _stats(mean, sd=0.0):
    return {"mean": mean, "sd": sd, "max": mean}


def _summary_row(task: str, strategy: str, noise: float = 0.0, **kw) -> dict:
    row = {
        "task": task, "strategy": strategy, "noise": noise, "recovery": "rebuild", "runs": 4,
        "converged": 1.0, "correct": 1.0, "wrong": 0.0,
        "answers": {"demo": _stats(1.0), "label": _stats(3.0), "feature": _stats(4.0), "location": _stats(7.0),
                    "total": _stats(15.5, 0.5774)},
        "criteria_answers": _stats(7.0), "executions": _stats(7.0), "bound_bits": _stats(6.3399),
        "efficiency": _stats(0.9057), "contradictions": _stats(0.0), "hellinger": _stats(0.6438),
        "placement_accept": _stats(0.9875), "seconds": _stats(0.0712),
    }
    row.update(kw)
    return row


SUMMARY = [
    _summary_row("make-sandwich", "paper"),
    _summary_row("serve-coffee", "per-action", correct=0.5, hellinger=_stats(None, None),
                 placement_accept=_stats(None, None)),
]
NOISY = [*SUMMARY, _summary_row("make-sandwich", "paper", noise=0.1, correct=0.75, wrong=0.25)]


def _simple_tables(text: str) -> list[tuple[list[str], list[list[str]]]]:
    """(header, rows) of each borderless summary table: cells are apart by two spaces or more."""
    lines = text.splitlines()
    out = []
    for k, line in enumerate(lines):
        if set(line.strip()) == {"─"}:
            header = re.split(r"\s{2,}", lines[k - 1].strip())
            rows = []
            for row in lines[k + 1 :]:
                if not row.strip():
                    break
                rows.append(re.split(r"\s{2,}", row.strip()))
            out.append((header, rows))
    return out


def _headline(text: str) -> None:
    assert "…" not in text
    head, rows = _simple_tables(text)[0]
    assert head == ["#", "task", "strategy", "runs", "correct", "answers"]
    assert rows == [["1", "make-sandwich", "paper", "4", "100%", "15.5 ± 0.6"],
                    ["2", "serve-coffee", "per-action", "4", "50%", "15.5 ± 0.6"]]


def test_the_summary_at_80_columns_puts_the_location_figures_in_a_third_table():
    text = _render(summary_table(SUMMARY), 80)
    assert _fits(text, 80)
    _headline(text)
    _, (detail_head, details), (loc_head, locs) = _simple_tables(text)
    assert detail_head == ["#", "label", "feature", "demo", "execs", "bits", "bits/ans", "s/run"]
    assert details[0] == ["1", "3.0", "4.0", "1.0", "7.0", "6.3", "0.91", "0.071"]
    assert loc_head == ["#", "hellinger", "loc ok"]
    assert locs == [["1", "0.64", "99%"], ["2", "–", "–"]]  # no location model to judge in run 2


def test_the_summary_at_120_columns_has_every_detail_in_one_table():
    text = _render(summary_table(SUMMARY), 120)
    assert _fits(text, 120)
    _headline(text)
    tables = _simple_tables(text)
    assert len(tables) == 2
    detail_head, details = tables[1]
    assert detail_head == ["#", "label", "feature", "demo", "execs", "bits", "bits/ans", "hellinger", "loc ok",
                           "s/run"]
    assert details[0] == ["1", "3.0", "4.0", "1.0", "7.0", "6.3", "0.91", "0.64", "99%", "0.071"]


def test_a_noisy_summary_at_80_columns_names_noise_and_recovery_and_the_wrong_share_apart():
    text = _render(summary_table(NOISY), 80)
    assert _fits(text, 80) and "…" not in text
    (head, rows), (detail_head, details), _ = _simple_tables(text)
    assert head == ["#", "task", "strategy", "noise", "runs", "correct", "answers"]
    assert [r[3] for r in rows] == ["0", "0", "0.1 rebuild"]
    assert rows[2][:6] == ["3", "make-sandwich", "paper", "0.1 rebuild", "4", "75%"]
    assert detail_head[:2] == ["#", "wrong"] and details[2][:2] == ["3", "25%"]


def test_the_summary_of_real_runs_renders_at_80_columns(paper_run):
    coffee = run_json(replay(SESSIONS / "paper-coffee.mcap").result)
    text = _render(summary_table(summarize([paper_run, coffee])), 80)
    assert _fits(text, 80)
    assert "…" not in text
    _, rows = _simple_tables(text)[0]
    assert [r[1:5] for r in rows] == [["make-sandwich", "paper", "1", "100%"], ["serve-coffee", "paper", "1", "100%"]]


# -- what the robot learned ------------------------------------------------------------------------------

@pytest.mark.parametrize("width", [80, 120])
def test_the_learned_table_names_each_action_and_its_criteria(width):
    result = replay(SESSIONS / "paper-sandwich.mcap").result
    text = _render(learned_table(result), width)
    assert _fits(text, width)
    rows = _rows(text)
    assert [(r[0], r[1], r[2], r[3], r[4]) for r in rows] == [
        ("1", "bread (bottom)", "shape: rectangle", "100%", "1"),
        ("2", "cheese", "color: yellow, size: small", "100%", "1"),
        ("3", "meat", "color: red, shape: circle", "100%", "1"),
        ("4", "bread (top)", "shape: rectangle", "100%", "1"),
    ]


# -- altl validate's report ----------------------------------------------------------------------------

def test_the_validate_report_at_80_columns_keeps_each_point_whole_and_never_shows_minus_zero():
    from typer.testing import CliRunner

    from altl.cli import app

    result = CliRunner().invoke(app, ["validate", "sandwich", "lunch"], env={"COLUMNS": "80"})
    assert result.exit_code == 0, result.output
    assert _fits(result.output, 80)
    points = re.findall(r"\((-?\d+\.\d\d), (-?\d+\.\d\d)\)", result.output)  # only a point on one line matches
    assert len(points) == 2 * 8  # expected and settled, for the four actions of each task
    assert not any(v.startswith("-0.00") for point in points for v in point)
    # lunch: 5·3·5·5·4·3⁷ − 1 conjunctions over its 12 attributes (k values: k + 1 choices each), grouped to be read
    assert "hypotheses per action: 3,280,499" in result.output


# -- the drawing through altl show ---------------------------------------------------------------------

def _books(folder: Path) -> Path:
    """A task of books stacked on a table at 80 cm: an atlas (24 × 5 cm), a hardcover (14 × 3.5 cm) and a
    paperback (10 × 2 cm), each mean where it settles."""
    (folder / "books-domain.yaml").write_text(
        "name: books\nattributes: {genre: [fiction, history, science], size: [paperback, hardcover, atlas], "
        "cover: [red, blue]}\ntiles: {by: size, paperback: {width: 10, thickness: 2}, hardcover: {width: 14, "
        "thickness: 3.5}, atlas: {width: 24, thickness: 5}}\ntable: {surface: 80}\n")
    (folder / "books.yaml").write_text(
        "name: shelve-books\ndomain: books-domain.yaml\nactions:\n"
        "  - {label: base, criteria: {size: atlas}, expectations: {mean: [0, 82.47], std: [5, 2]}}\n"
        "  - {label: middle, criteria: {genre: history, size: hardcover},\n"
        "     expectations: {mean: [0, 86.7], std: [5, 2]}}\n"
        "  - {label: top, criteria: {genre: fiction, size: paperback},\n"
        "     expectations: {mean: [0, 89.43], std: [5, 2]}}\n")
    return folder / "books.yaml"


def _view(text: str) -> list[str]:
    """The side view of ``altl show``: the lines from its heading to the surface."""
    lines = text.splitlines()
    start = next(k for k, line in enumerate(lines) if line.startswith("The goal stack")) + 1
    return lines[start:next(k for k in range(start, len(lines)) if lines[k].startswith("▔"))]


def test_tiles_thicker_than_blocks_are_drawn_in_adjacent_rows_from_the_table_top(tmp_path):
    from typer.testing import CliRunner

    from altl.cli.app import app

    task = _books(tmp_path)
    shown = CliRunner().invoke(app, ["show", str(task)], env={"COLUMNS": "80"})
    assert shown.exit_code == 0, shown.output
    view = _view(shown.stdout)
    first = next(k for k, line in enumerate(view) if line.strip())
    widths = [len(line.strip()) for line in view[first:]]  # the stack's rows, top first, to the table top
    assert 0 not in widths  # no empty row inside the stack or under it
    # at 0.5 cm a column: the paperback 20 columns wide, the hardcover 28, the atlas 48; a row a cm
    assert widths[:2] == [20, 20] and widths[-5:] == [48] * 5  # the atlas whole, on the table line
    assert widths[2:-5] in ([28] * 3, [28] * 4)  # the hardcover: 3.5 cm, between them, on the atlas


def test_show_at_200_columns_draws_the_stack_that_wide_with_every_label_whole():
    from typer.testing import CliRunner

    from altl.cli.app import app

    shown = CliRunner().invoke(app, ["show", "sandwich"], env={"COLUMNS": "200"})
    assert shown.exit_code == 0, shown.output
    view = _view(shown.stdout)
    surface = next(line for line in shown.stdout.splitlines() if line.startswith("▔"))
    assert cell_len(surface) == 200
    for label in ("large blue rectangle", "small yellow triangle", "small red circle", "small green rectangle"):
        assert any(label in line for line in view), label
    assert "…" not in "".join(view)


def test_titles_notes_and_the_learned_table_are_not_padded_to_the_table_width():
    # rich pads a left-justified title or caption with spaces to the table's width: a file or a
    # copy of the output had lines ending in tens of spaces
    report = replay(SESSIONS / "paper-sandwich.mcap")
    shown = _render(table_two(run_json(report.result), title="the paper's sandwich", notes=["a note of the replay"]),
                    120)
    lines = shown.splitlines()
    assert lines[0] == "the paper's sandwich"
    assert lines[-1] == "a note of the replay"
    assert _render(learned_table(report.result), 120).splitlines()[0] == "What the robot learned"
