"""The words a teacher sees: each kind of question and its explanation, on the bundled sandwich task."""

from __future__ import annotations

from pathlib import Path

from altl.core.domain import Action, Criteria, Domain, Expectation, Task, Tile
from altl.evaluation.runner import TrialSpec, build_config
from altl.learning.version_space import VersionSpace
from altl.sessions.loop import Session
from altl.teachers import OracleTeacher, Question
from altl.teachers.wording import explain_criteria, explain_location, question_text

TASKS = Path(__file__).resolve().parents[2] / "tasks"
BREAD_BOTTOM, CHEESE, MEAT, BREAD_TOP = range(4)  # the sandwich's actions, bottom of the stack first
COLOR, SIZE, SHAPE = range(3)  # the blocks domain's attributes in file order
RED, SMALL = 0, 0  # the first values of color and size in the blocks domain


def _paper(task, obj_id):
    """An object of the task file's ``paper`` scene by its id."""
    return next(o for o in task.scenes["paper"] if o.id == obj_id)


def _space_after_demos(task, action, n_demos):
    """The action's version space after the task file's first ``n_demos`` demonstrations."""
    space = VersionSpace(tuple(len(v) for _, v in task.domain.attributes))
    for demo in task.demonstrations[:n_demos]:
        space = space.with_positive(demo[action].obj)
    return space


# -- question texts ----------------------------------------------------------------------------------

def test_label_question_names_the_object_by_id_and_description(sandwich):
    text = question_text(sandwich, "label", BREAD_TOP, obj=_paper(sandwich, 3))
    assert text == "Can I use object 3 (small yellow circle) for bread (top)?"


def test_label_question_on_a_large_object(sandwich):
    text = question_text(sandwich, "label", BREAD_BOTTOM, obj=_paper(sandwich, 4))
    assert text == "Can I use object 4 (large green rectangle) for bread (bottom)?"


def test_feature_question_names_the_attribute_and_the_value(sandwich):
    text = question_text(sandwich, "feature", MEAT, obj=_paper(sandwich, 2), attribute=COLOR, value=RED)
    assert text == "Does the color (red) matter for meat?"


def test_feature_question_about_size(sandwich):
    text = question_text(sandwich, "feature", CHEESE, obj=_paper(sandwich, 3), attribute=SIZE, value=SMALL)
    assert text == "Does the size (small) matter for cheese?"


def test_location_question_names_the_object_the_action_and_the_point_in_cm(sandwich):
    text = question_text(sandwich, "location", MEAT, obj=_paper(sandwich, 2), point=(-3.2410779, 29.3978449))
    assert text == "Can object 2 (small red circle) go here for meat? x = -3.2 cm, z = 29.4 cm"


# -- explanations ------------------------------------------------------------------------------------

def test_label_explanation_lists_the_hypotheses_and_counts_those_that_accept(sandwich):
    # After demonstration 1 the meat was a small red circle: 7 hypotheses, 3 of which ignore colour
    # and so accept the small yellow circle (object 3).
    space = _space_after_demos(sandwich, MEAT, 1)
    text = explain_criteria(sandwich, space, "label", MEAT, _paper(sandwich, 3), None)
    assert text == (
        "For meat the robot still has 7 hypotheses: color: red; size: small; color: red, size: small; "
        "shape: circle; color: red, shape: circle; size: small, shape: circle; "
        "color: red, size: small, shape: circle. "
        "3 of them accept object 3 (small yellow circle). Say y if it can be used for meat, n if not."
    )


def test_feature_explanation_counts_the_hypotheses_that_constrain_the_attribute(sandwich):
    # Both demonstrations used red circles (small, then large): size is out, 3 hypotheses remain.
    space = _space_after_demos(sandwich, MEAT, 2)
    text = explain_criteria(sandwich, space, "feature", MEAT, _paper(sandwich, 2), COLOR)
    assert text == (
        "For meat the robot still has 3 hypotheses: color: red; shape: circle; color: red, shape: circle. "
        "2 of them require a particular color. Say y if the color matters for meat "
        "(only objects with this color will do), n if any color will do."
    )


def test_explanation_names_at_most_eight_hypotheses_and_counts_the_rest():
    # Four binary attributes: one positive example leaves 2⁴ − 1 = 15 hypotheses.
    domain = Domain("flags", (("a", ("a0", "a1")), ("b", ("b0", "b1")), ("c", ("c0", "c1")),
                              ("d", ("d0", "d1"))), tile_by="a",
                    tiles={"a0": Tile(8.0, 3.0), "a1": Tile(12.0, 4.0)})
    task = Task("flags", domain, (Action("stack", Criteria(((0, 1),)), Expectation((0.0, 22.0), (5.0, 2.0))),))
    obj = domain.parse_object("a1 b0 c1 d0", id=7)
    space = VersionSpace((2, 2, 2, 2)).with_positive(obj)
    text = explain_criteria(task, space, "label", 0, obj, None)
    assert text.startswith("For stack the robot still has 15 hypotheses: a: a1; b: b0; a: a1, b: b0; c: c1; ")
    assert text.count(";") == 7  # eight hypotheses named, separated by seven semicolons
    assert "a: a1, b: b0, c: c1. " not in text  # the ninth is not named ...
    assert "(and 7 more). 15 of them accept object 7 (a1 b0 c1 d0)." in text  # ... but counted


def test_explanation_agrees_in_number_when_one_hypothesis_qualifies(sandwich):
    # Both demonstrations and a yes to "does the color matter" leave color: red and
    # color: red, shape: circle: exactly one hypothesis requires a particular shape.
    space = _space_after_demos(sandwich, MEAT, 2).with_feature(COLOR, True)
    text = explain_criteria(sandwich, space, "feature", MEAT, _paper(sandwich, 2), SHAPE)
    assert "1 of them requires a particular shape." in text


def test_location_explanation_gives_where_it_settled_and_how_far_it_aimed(sandwich):
    text = explain_location("meat", _paper(sandwich, 2), (-3.2410779, 29.3978449), 0.6415067, 21.0)
    assert text == ("The robot placed object 2 where it settled at x = -3.2 cm, z = 29.4 cm (x = 0 is the "
                    "assembly spot; the table top is at z = 21.0 cm). It aimed 64% of the way from where it "
                    "expects meat to the edge of the places it would consider. Say y if meat may end up there, "
                    "n if not.")


# -- in a session --------------------------------------------------------------------------------------

class _Listening:
    """The oracle, writing down every question it is asked."""

    kind = "oracle"

    def __init__(self, oracle: OracleTeacher) -> None:
        self.oracle, self.questions = oracle, []

    def answer(self, question: Question) -> bool:
        self.questions.append(question)
        return self.oracle.answer(question)

    def demonstrate(self, table, index):
        return self.oracle.demonstrate(table, index)

    def confirm_contradiction(self, message: str) -> bool:
        return self.oracle.confirm_contradiction(message)


def test_a_sandwich_session_asks_in_these_words(sandwich):
    # The committed sessions/paper-sandwich.mcap: the paper's scene, seed 2370.
    config, rngs = build_config(TrialSpec(str(TASKS / "sandwich.yaml"), scene="paper", seed=2370), sandwich)
    teacher = _Listening(OracleTeacher(sandwich, config.options, rngs.teacher))
    Session(config, teacher, rngs, lambda event: None).run()
    criteria = [q.text for q in teacher.questions if q.kind != "location"]
    assert criteria == [
        "Does the color (red) matter for meat?",
        "Does the shape (circle) matter for meat?",
        "Can I use object 3 (small yellow circle) for bread (top)?",
        "Does the size (small) matter for bread (top)?",
        "Does the size (small) matter for cheese?",
        "Can I use object 1 (small blue rectangle) for cheese?",
        "Can I use object 1 (small blue rectangle) for bread (bottom)?",
    ]
    kinds = [q.kind for q in teacher.questions]
    # A location question follows every criteria question but a "no" to a label question (objects 3
    # and 1 are not bread (top) and cheese: a rejected object does not teach where the action goes).
    assert kinds == ["feature", "location", "feature", "location", "label", "feature", "location",
                     "feature", "location", "label", "label", "location"]
    locations = [q for q in teacher.questions if q.kind == "location"]
    assert all(q.text.startswith("Can object ") and " go here for " in q.text and q.text.endswith(" cm")
               for q in locations)
    assert locations[0].explain.startswith("The robot placed object 2 where it settled at x = ")
    assert all(q.explain for q in teacher.questions)  # every question can be explained with '?'


def test_a_point_that_rounds_to_zero_is_said_without_a_minus(sandwich):
    text = question_text(sandwich, "location", BREAD_TOP, obj=_paper(sandwich, 4), point=(-0.04, 32.94))
    assert text.endswith("x = 0.0 cm, z = 32.9 cm")


def test_the_location_explanation_says_a_point_that_rounds_to_zero_without_a_minus(sandwich):
    text = explain_location("meat", _paper(sandwich, 2), (-0.04, 29.3978449), 0.5)
    assert "settled at x = 0.0 cm, z = 29.4 cm" in text
