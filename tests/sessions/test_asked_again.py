"""The line said before a question asked again: why it comes again, in the learner's own odds."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from altl.cli.app import app
from altl.sessions.asked_again import Asked, again_reason

KEY = ("feature", 2, 1)


def test_a_first_question_has_no_line():
    assert again_reason((Asked(("label", 0, 3), True, 0.9),), KEY) is None


def test_an_answer_the_learner_held_unlikely_went_against_what_it_had_learned():
    # 'no' when it had held 'yes' 80 % likely: 'no' had a 20 % chance
    line = again_reason((Asked(KEY, False, 0.8),), KEY)
    assert line == ("I am asking this again: your earlier 'no' went against what I had learned (I thought 'no' "
                    "had a 20% chance), so I want to be sure.")


def test_a_close_call_is_not_said_to_go_against_anything():
    # 'no' at 47 %: the learner could not call it either way, it is only not sure enough yet
    for yes_before in (0.53, 0.5, 0.66):
        line = again_reason((Asked(KEY, False, yes_before),), KEY)
        assert line == "I am asking this again: I am not yet sure enough (you said 'no' before)."


def test_the_latest_answer_to_the_same_question_is_the_one_named():
    asked = (Asked(KEY, True, 0.1), Asked(("label", 2, 1), False, 0.5), Asked(KEY, True, 0.9))
    assert again_reason(asked, KEY) == "I am asking this again: I am not yet sure enough (you said 'yes' before)."


def test_a_label_question_about_an_object_with_the_same_values_is_asked_again(tmp_path):
    # sandwich, random scenes, trial 3: objects 1 and 4 are both a small green rectangle
    out = tmp_path / "runs.json"
    r = CliRunner().invoke(app, ["evaluate", "sandwich", "--scene", "random", "--trials", "4", "--noise", "0.1",
                                 "--teacher-error", "0.1", "--json", str(out)])
    assert r.exit_code == 0, r.output
    looks_alike = 0
    for run in json.loads(out.read_text())["runs"]:
        codes = {o["id"]: tuple(v for k, v in o.items() if k != "id") for o in run["scene_objects"]}
        asked: dict[tuple, int] = {}  # what was asked → the object it named last
        for row in run["trace"]:
            q = row["query"]
            if q is None or q["kind"] not in ("label", "feature"):
                continue
            key = (row["action"], "feature", q["feature"]) if q["kind"] == "feature" else (
                row["action"], "label", codes[q["object"]])
            assert (row["again"] is not None) == (key in asked), (run["trial"], row["iteration"])
            if key in asked and q["kind"] == "label" and asked[key] != q["object"]:
                looks_alike += 1
                assert row["again"].startswith(f"I am asking this again, about an object like object {asked[key]}:")
            asked[key] = q["object"]
    assert looks_alike > 0
