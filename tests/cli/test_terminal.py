"""The terminal teacher's demonstration step: ``3``, ``large green rectangle``, optionally ``@ X``."""

from __future__ import annotations

import io
import re

import pytest
from rich.console import Console

from altl.cli.steps import parse_step
from altl.cli.terminal import TerminalTeacher
from altl.errors import InputError
from altl.teachers.protocol import Demonstration, Quit
from altl.world.table import Table


@pytest.fixture
def by_id(sandwich):
    """The sandwich's ``paper`` scene by id: 1 small blue rectangle, 2 small red circle,
    3 small yellow circle, 4 large green rectangle."""
    return {o.id: o for o in sandwich.scenes["paper"]}


def _words(task, obj) -> str:
    return task.domain.describe(obj)


# -- accepted steps ----------------------------------------------------------------------------------

def test_a_scene_id_picks_that_object_at_the_assembly_spot(sandwich, by_id):
    obj, x = parse_step(sandwich, by_id, "3")
    assert obj is by_id[3] and x == 0.0
    assert _words(sandwich, obj) == "small yellow circle"


def test_a_description_no_parked_object_fits_names_a_new_object_without_an_id(sandwich, by_id):
    obj, x = parse_step(sandwich, by_id, "large red rectangle")
    assert _words(sandwich, obj) == "large red rectangle"
    assert obj.id is None and x == 0.0


@pytest.mark.parametrize("line", ["large green rectangle", "green large rectangle", "rectangle green large @ 2"])
def test_a_description_one_parked_object_fits_picks_that_object(sandwich, by_id, line):
    obj, _ = parse_step(sandwich, by_id, line)
    assert obj is by_id[4]


def test_a_description_two_parked_objects_fit_asks_for_the_id(sandwich, by_id):
    twice = {**by_id, 5: by_id[4].with_id(5)}
    with pytest.raises(InputError, match="objects 4 and 5 on the table both fit that description: type the id"):
        parse_step(sandwich, twice, "large green rectangle")


def test_a_description_may_give_the_values_in_any_order(sandwich, by_id):
    obj, _ = parse_step(sandwich, by_id, "rectangle green large")
    assert sandwich.domain.object_values(obj) == {"color": "green", "size": "large", "shape": "rectangle"}


@pytest.mark.parametrize("line", ["LARGE Green rectangle", "Large green Rectangle @ 0"])
def test_a_description_may_be_written_in_other_capitals(sandwich, by_id, line):
    obj, _ = parse_step(sandwich, by_id, line)
    assert obj is by_id[4]


def _marked(folder, marks: str, mark: str):
    """A task of one action over sizes and ``marks`` (YAML list items), whose criteria are ``mark``."""
    from altl.files.taskfile import load_task

    (folder / "d.yaml").write_text(f"name: marks\nattributes: {{size: [small, large], mark: [{marks}]}}\n"
                                   "tiles: {by: size, small: {width: 8, thickness: 3}, large: "
                                   "{width: 12, thickness: 4}}\ntable: {surface: 21}\n")
    (folder / "t.yaml").write_text("name: marked\ndomain: d.yaml\nactions:\n  - {label: base, criteria: "
                                   f"{{mark: {mark}}}, expectations: {{mean: [0, 22.5], std: [5, 2]}}}}\n")
    return load_task(folder / "t.yaml")


def test_capitals_are_read_as_written_where_the_domain_has_values_that_differ_only_in_them(tmp_path):
    task = _marked(tmp_path, "Red, red", "Red")
    assert task.domain.object_values(parse_step(task, {}, "LARGE red")[0]) == {"size": "large", "mark": "red"}
    assert task.domain.object_values(parse_step(task, {}, "large Red")[0]) == {"size": "large", "mark": "Red"}
    with pytest.raises(InputError, match="'RED' is not a value of any attribute"):
        parse_step(task, {}, "large RED")


@pytest.mark.parametrize(("line", "x"), [
    ("large green rectangle @ 1.5", 1.5),
    ("large green rectangle@-2", -2.0),
    ("large green rectangle @ 100", 100.0),
    ("large green rectangle @ -100", -100.0),
    ("large green rectangle @ 1e1", 10.0),
])
def test_an_offset_after_the_at_sign_is_the_x_in_cm(sandwich, by_id, line, x):
    obj, got = parse_step(sandwich, by_id, line)
    assert _words(sandwich, obj) == "large green rectangle"
    assert got == x


def test_an_id_takes_an_offset_too(sandwich, by_id):
    obj, x = parse_step(sandwich, by_id, "4 @ -3.25")
    assert obj is by_id[4] and x == -3.25


def test_spaces_around_the_parts_do_not_matter(sandwich, by_id):
    obj, x = parse_step(sandwich, by_id, "  2   @   0.5 ")
    assert obj is by_id[2] and x == 0.5


# -- rejected steps ----------------------------------------------------------------------------------

@pytest.mark.parametrize(("line", "message"), [
    ("", "no object given"),
    ("   ", "no object given"),
    ("@ 2", "no object given"),
    ("9", "there is no object 9 on the table (ids: 1, 2, 3, 4)"),
    ("0", "there is no object 0 on the table (ids: 1, 2, 3, 4)"),
    ("3 @ abc", "'abc' is not a number of cm"),
    ("3 @ 1_000", "'1_000' is not a number of cm"),  # Python's float() reads both
    ("3 @ \u0663", "'\u0663' is not a number of cm"),
    ("3 @ 1 @ 2", "one '@ X' at most, after the object"),
    ("3 @ 500.5", "at 500.5 cm the small yellow circle is off the table (it is 8 cm wide): at most 496 cm either "
                  "side of the assembly spot"),
    ("3 @ -750", "at -750 cm the small yellow circle is off the table (it is 8 cm wide): at most 496 cm either "
                 "side of the assembly spot"),
    ("3 @ inf", "at inf cm the small yellow circle is off the table (it is 8 cm wide): at most 496 cm either side "
                "of the assembly spot"),
    ("3 @ 496.5", "at 496.5 cm the small yellow circle would overhang the table's end (it is 8 cm wide): at most "
                  "496 cm either side of the assembly spot"),
    ("3 @ -497", "at -497 cm the small yellow circle would overhang the table's end (it is 8 cm wide): at most "
                 "496 cm either side of the assembly spot"),
    ("purple circle", "'purple' is not a value of any attribute"),
    ("large circle", "no object on the table is 'large circle', and a new object needs its color too"),
    ("small circle", "objects 2 and 3 on the table are 'small circle': type the id of the one you mean, or its "
                     "color too"),
    ("circle", "objects 2 and 3 on the table are 'circle': type the id of the one you mean, or its color and size "
               "too"),
    ("large small red circle", "size given twice (large, small)"),
    ("-3", "'-3' is not a value of any attribute"),
])
def test_invalid_steps_say_what_is_wrong(sandwich, by_id, line, message):
    with pytest.raises(InputError) as caught:
        parse_step(sandwich, by_id, line)
    assert caught.value.message == message


@pytest.mark.parametrize("line", ["large rectangle", "green", "rectangle large @ 1"])
def test_some_values_of_one_parked_object_take_that_object(sandwich, by_id, line):
    obj, _ = parse_step(sandwich, by_id, line)
    assert obj is by_id[4]  # the large green rectangle: no other parked object is large, or green


def test_a_step_can_go_wherever_a_task_file_may_expect_it_on_the_table(sandwich, by_id):
    # a task's expectation may lie 300 cm off the spot (side by side, not stacked): a person can put it there
    obj, x = parse_step(sandwich, by_id, "3 @ 300")
    assert obj is by_id[3] and x == 300.0


def test_a_tile_may_reach_the_table_end_exactly(sandwich, by_id):
    assert parse_step(sandwich, by_id, "3 @ -496") == (by_id[3], -496.0)  # 8 cm wide: its edge at -500


def test_nan_is_not_an_offset(sandwich, by_id):
    with pytest.raises(InputError):
        parse_step(sandwich, by_id, "3 @ nan")


def test_an_at_sign_without_a_number_is_an_error(sandwich, by_id):
    with pytest.raises(InputError):
        parse_step(sandwich, by_id, "3 @")


def test_a_superscript_digit_is_an_input_error(sandwich, by_id):
    with pytest.raises(InputError):
        parse_step(sandwich, by_id, "³")


# -- the steps at the terminal -------------------------------------------------------------------------

def _teacher(task, lines: list[str]):
    """A terminal teacher reading ``lines`` (then end of input) and printing into a string."""
    out = io.StringIO()
    console = Console(file=out, width=80, color_system=None)
    pending = iter(lines)

    def read() -> str:
        line = next(pending, None)
        if line is None:
            raise EOFError
        return line

    return TerminalTeacher(task, task.scenes["paper"], console, read=read), out


def test_a_demonstration_reprompts_after_an_invalid_step_and_uses_the_defaults(sandwich):
    # 9 is not on the table; then 4; two empty lines take the task file's first demonstration
    # (small yellow triangle, small red circle); the last step gives an offset.
    teacher, out = _teacher(sandwich, ["9", "4", "", "", "1 @ 2"])
    demo = teacher.demonstrate(Table(sandwich.domain, sandwich.scenes["paper"]), 0)
    assert isinstance(demo, Demonstration)
    placements = demo.placements
    assert [_words(sandwich, p.obj) for p in placements] == [
        "large green rectangle", "small yellow triangle", "small red circle", "small blue rectangle"]
    assert placements[3].commanded[0] == 2.0
    text = " ".join(out.getvalue().split())  # the console wraps long lines at 80 columns
    assert "there is no object 9 on the table (ids: 1, 2, 3, 4). Try e.g. '1', 'small blue rectangle'" in text
    assert "1/4 bread (bottom) [large blue rectangle (new)]: " in text  # the default is offered ...
    assert "a parked one by its id, or a new one where marked (new)" in text  # ... and said to be not parked
    assert text.count("1/4 bread (bottom)") == 2  # asked again after the invalid step
    assert "4/4 bread (top) [small green rectangle (new)]: " in text


def test_q_during_a_demonstration_ends_the_session(sandwich):
    teacher, _ = _teacher(sandwich, ["4", "q"])
    assert teacher.demonstrate(Table(sandwich.domain, sandwich.scenes["paper"]), 0) == Quit("quit")


def test_end_of_input_during_a_demonstration_ends_the_session(sandwich):
    teacher, _ = _teacher(sandwich, ["4"])
    assert teacher.demonstrate(Table(sandwich.domain, sandwich.scenes["paper"]), 0) == Quit("end of input")


def test_u_in_a_demonstration_takes_the_last_step_back_and_asks_it_again(sandwich):
    # 4, then 2 taken back, then 3 instead: the stack is 4, 3, then the task file's last two steps.
    teacher, out = _teacher(sandwich, ["4", "2", "u", "3", "", ""])
    table = Table(sandwich.domain, sandwich.scenes["paper"])
    demo = teacher.demonstrate(table, 0)
    assert isinstance(demo, Demonstration)
    assert [p.obj.id for p in demo.placements] == [4, 3, 2, None]  # Enter on small red circle: object 2
    assert [t.obj.id for t in table.tiles()] == [4, 3, 2, None]  # the taken-back 2 is off the table
    assert len(demo.snapshots) == 4 and [t.obj.id for t in demo.snapshots[1].placed] == [4, 3]
    fresh = Table(sandwich.domain, sandwich.scenes["paper"])
    for p in demo.placements:  # what is on the table is what a table without the taken-back step has
        fresh.place(p.obj, p.commanded)
    assert [(t.x, t.z) for t in fresh.tiles()] == [(t.x, t.z) for t in table.tiles()]
    text = " ".join(out.getvalue().split())
    assert "3/4 meat [2 small red circle]: Took back step 2; cheese again." in text  # u typed at step 3
    assert text.count("2/4 cheese") == 2  # asked, then asked again after the take-back


def test_u_at_the_first_step_says_there_is_nothing_to_take_back(sandwich):
    teacher, out = _teacher(sandwich, ["u", "4", "", "", ""])
    demo = teacher.demonstrate(Table(sandwich.domain, sandwich.scenes["paper"]), 0)
    assert isinstance(demo, Demonstration) and demo.placements[0].obj.id == 4
    assert "Nothing to take back in this demonstration yet." in out.getvalue()
    assert "not a value of any attribute" not in out.getvalue()


def test_question_mark_in_a_demonstration_explains_the_step_line(sandwich):
    teacher, out = _teacher(sandwich, ["?", "4", "", "", ""])
    demo = teacher.demonstrate(Table(sandwich.domain, sandwich.scenes["paper"]), 0)
    assert isinstance(demo, Demonstration) and demo.placements[0].obj.id == 4
    text = " ".join(out.getvalue().split())
    assert "A step names the object you put down for this action: its scene id" in text
    assert "'@ X'" in text and "not a value of any attribute" not in text
    assert text.count("1/4 bread (bottom)") == 2  # the same step asked again after the explanation


def test_the_drawings_of_a_demonstration_say_it_is_yours(sandwich):
    teacher, out = _teacher(sandwich, ["4", "", "", ""])
    teacher.demonstrate(Table(sandwich.domain, sandwich.scenes["paper"]), 0)
    assert out.getvalue().count("your demonstration, bottom first: 4 large green rectangle") == 4


def test_a_question_over_the_robot_s_execution_says_so(sandwich):
    from altl.teachers.protocol import LabelQuestion

    teacher, out = _teacher(sandwich, ["4", "", "", "", "y", "y"])
    table = Table(sandwich.domain, sandwich.scenes["paper"])
    teacher.demonstrate(table, 0)
    question = LabelQuestion(action=0, text="Can I use object 4?", obj=sandwich.scenes["paper"][3])
    teacher.table = table
    teacher.answer(question)  # nothing moved since the demonstration: still yours
    assert out.getvalue().count("your demonstration, bottom first") == 5
    table.reset()
    table.place(sandwich.scenes["paper"][3], (0.0, 21.0))  # the robot executes: 4 first
    teacher.answer(question)
    assert "the robot's execution, bottom first: 4 large green rectangle" in " ".join(out.getvalue().split())


def test_an_at_sign_inside_a_value_is_part_of_the_description(tmp_path):
    task = _marked(tmp_path, "a@b, plain", "a@b")
    for line, x in (("large a@b", 0.0), ("large a@b @ 1.5", 1.5), ("a@b large@-2", -2.0)):
        obj, got = parse_step(task, {}, line)
        assert task.domain.object_values(obj) == {"size": "large", "mark": "a@b"} and got == x
    with pytest.raises(InputError, match="'x' is not a number of cm"):
        parse_step(task, {}, "large plain @ x")


def test_a_question_about_the_next_step_says_the_robot_stopped_there_to_ask(sandwich):
    from altl.teachers.protocol import LabelQuestion

    teacher, out = _teacher(sandwich, ["y", "y"])
    table = Table(sandwich.domain, sandwich.scenes["paper"])
    table.place(sandwich.scenes["paper"][3], (0.0, 21.0))  # the robot placed the bottom bread, then asks
    teacher.table = table
    teacher.answer(LabelQuestion(action=1, text="Can I use object 3 for cheese?", obj=sandwich.scenes["paper"][2]))
    said = " ".join(out.getvalue().split())
    assert "the robot's execution so far (it stops to ask about cheese), bottom first: 4 large green" in said
    teacher.answer(LabelQuestion(action=0, text="Can I use object 4?", obj=sandwich.scenes["paper"][3]))
    assert " ".join(out.getvalue().split()).count("stops to ask") == 1  # a step it placed: no such words


def test_a_question_over_a_long_shelf_shows_the_ids_and_a_demonstration_step_shows_it_all():
    import numpy as np

    from altl.files.taskfile import load_task
    from altl.teachers.protocol import LabelQuestion
    from altl.world.scenes import random_scene
    from tests.conftest import TASKS

    lunch = load_task(TASKS / "lunch.yaml")
    scene = random_scene(lunch, np.random.default_rng(0), 12)  # twelve objects of 12 attributes: a line each
    out = io.StringIO()
    console = Console(file=out, width=80, color_system=None)
    lines = iter(["y"])
    teacher = TerminalTeacher(lunch, scene, console, read=lambda: next(lines))
    teacher.table = Table(lunch.domain, scene)
    teacher.answer(LabelQuestion(action=0, text="Can I use object 3 for board?", obj=scene[2]))
    said = " ".join(out.getvalue().split())
    chips = re.search(r"parked beside the stack: (.*?) Can I use", said)
    assert chips and re.sub(r"[^\d ]", "", chips[1]).split() == [str(o.id) for o in scene]  # the ids alone
    assert "pick by id or description" not in said
    teacher.show(Table(lunch.domain, scene))  # as a demonstration step does
    assert "pick by id or description" in " ".join(out.getvalue().split())
