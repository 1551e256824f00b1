"""The line said before a question asked again: why it comes again, in the learner's own odds."""

from __future__ import annotations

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
