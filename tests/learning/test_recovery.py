"""Recovery from contradictions: the policies by name, and the rebuild rule's order of trust."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from altl.core.domain import Criteria
from altl.core.options import Options
from altl.errors import ContradictionError, InputError
from altl.learning.learner import Evidence, Learner
from altl.learning.recovery import MAX_VERIFY_DEMOS, RECOVERY_RULES, get_policy, rebuild

COLOR, SIZE, SHAPE = 0, 1, 2


def _observed(task, action, *evidence):
    learner = Learner.start(task, Options())
    for ev in evidence:
        learner, _ = learner.observe(action, ev)
    return learner


def test_rebuild_drops_conflicting_answers_and_keeps_demonstrations(sandwich):
    d = sandwich.domain
    demo_a = Evidence("demonstration", True, obj=d.parse_object("large blue rectangle"))
    wrong_no = Evidence("label", False, obj=d.parse_object("large red rectangle", id=2))  # a lie
    size_no = Evidence("feature", False, attribute=SIZE)  # true: bread's size does not matter
    demo_c = Evidence("demonstration", True, obj=d.parse_object("small green rectangle"))
    learner = _observed(sandwich, 0, demo_a, wrong_no, size_no)
    # {1,3,5,7} after the lie, {1,5} after "size does not matter": {color}, {color, shape}.
    assert learner.spaces[0].size == 2
    with pytest.raises(ContradictionError):
        learner.observe(0, demo_c)  # a green one: only {shape} would accept it, and it is gone
    others = learner.spaces[1:]
    recovered, update, dropped = rebuild(learner, 0, demo_c)
    assert dropped == [wrong_no]
    assert recovered.spaces[0].hypotheses() == [Criteria.from_mapping(d, {"shape": "rectangle"})]
    assert recovered.evidence[0] == (demo_a, size_no, demo_c)
    assert (update.size_before, update.size_after) == (2, 1)
    assert recovered.spaces[1:] == others
    assert learner.spaces[0].size == 2  # the learner it came from is unchanged


def test_rebuild_keeps_every_answer_that_still_fits(sandwich):
    d = sandwich.domain
    demo_a = Evidence("demonstration", True, obj=d.parse_object("small yellow triangle"))
    color_yes = Evidence("feature", True, attribute=COLOR)
    wrong_size = Evidence("feature", False, attribute=SIZE)  # a lie: cheese must be small
    square = Evidence("label", True, obj=d.parse_object("small yellow square", id=3))
    learner = _observed(sandwich, 1, demo_a, color_yes, wrong_size, square)
    assert learner.spaces[1].size == 1  # {color}
    big = Evidence("demonstration", True, obj=d.parse_object("large yellow square"))
    recovered, _, dropped = rebuild(learner, 1, big)
    assert dropped == []
    assert recovered.evidence[1] == (demo_a, color_yes, wrong_size, square, big)
    assert recovered.spaces[1].hypotheses() == [Criteria.from_mapping(d, {"color": "yellow"})]


def test_rebuild_lets_the_newer_of_two_conflicting_answers_win(sandwich):
    d = sandwich.domain
    demo = Evidence("demonstration", True, obj=d.parse_object("small yellow triangle"))
    color_yes = Evidence("feature", True, attribute=COLOR)  # older: "the colour matters"
    # By hand: the demonstration leaves the 7 non-empty subsets of {yellow, small, triangle};
    # "colour matters" keeps the 4 with yellow; each of them rejects a blue object.
    learner = _observed(sandwich, 1, demo, color_yes)
    assert learner.spaces[1].size == 4
    blue_yes = Evidence("label", True, obj=d.parse_object("small blue triangle", id=4))  # newer: "blue will do"
    with pytest.raises(ContradictionError):
        learner.observe(1, blue_yes)
    recovered, update, dropped = rebuild(learner, 1, blue_yes)
    assert dropped == [color_yes]
    assert recovered.evidence[1] == (demo, blue_yes)
    assert set(recovered.spaces[1].hypotheses()) == {
        Criteria.from_mapping(d, {"size": "small"}),
        Criteria.from_mapping(d, {"shape": "triangle"}),
        Criteria.from_mapping(d, {"size": "small", "shape": "triangle"}),
    }
    assert (update.size_before, update.size_after) == (4, 3)


def test_rebuild_keeps_an_answer_in_between_that_fits_both(sandwich):
    d = sandwich.domain
    demo = Evidence("demonstration", True, obj=d.parse_object("small yellow triangle"))
    color_yes = Evidence("feature", True, attribute=COLOR)
    size_yes = Evidence("feature", True, attribute=SIZE)  # fits the newest answer and the oldest
    blue_yes = Evidence("label", True, obj=d.parse_object("small blue triangle", id=4))
    learner = _observed(sandwich, 1, demo, color_yes, size_yes)
    recovered, _, dropped = rebuild(learner, 1, blue_yes)
    assert dropped == [color_yes]
    assert recovered.evidence[1] == (demo, size_yes, blue_yes)
    assert set(recovered.spaces[1].hypotheses()) == {
        Criteria.from_mapping(d, {"size": "small"}),
        Criteria.from_mapping(d, {"size": "small", "shape": "triangle"}),
    }


def test_docs_method_describes_every_rule():
    method = (Path(__file__).resolve().parents[2] / "docs" / "method.md").read_text()
    rules = method[method.index("the **recovery rule** applies"):]
    described = re.findall(r"^  - `([\w-]+)`(?: \(default\))?:", rules[:rules.index("\n\n")], flags=re.M)
    assert sorted(described) == sorted(RECOVERY_RULES)


def test_policies_by_name(sandwich):
    assert RECOVERY_RULES == ("rebuild", "verify", "none")
    assert [get_policy(name).name for name in RECOVERY_RULES] == list(RECOVERY_RULES)
    with pytest.raises(InputError, match="unknown rule 'undo'"):
        get_policy("undo")


def test_none_keeps_the_space_and_rebuild_rebuilds(sandwich):
    d = sandwich.domain
    demo = Evidence("demonstration", True, obj=d.parse_object("small yellow triangle"))
    learner = _observed(sandwich, 1, demo, Evidence("feature", True, attribute=COLOR))
    blue_yes = Evidence("label", True, obj=d.parse_object("small blue triangle", id=4))
    kept = get_policy("none").resolve(learner, 1, blue_yes, "it contradicts")
    assert kept.learner is learner and (kept.update.size_before, kept.update.size_after) == (4, 4)
    assert kept.note == "it contradicts"
    for name in ("rebuild", "verify"):
        rebuilt = get_policy(name).resolve(learner, 1, blue_yes, "it contradicts")
        assert rebuilt.learner.spaces[1].size == 3
        assert rebuilt.note == "it contradicts; rebuilt, dropping 1 earlier answer"
    # sessions recorded before the demo_conflict option replay with the older note
    older = get_policy("rebuild", "older").resolve(learner, 1, blue_yes, "it contradicts")
    assert older.note == "it contradicts; rebuilt, dropping 1 earlier answer(s)"


def test_a_new_demonstration_wins_over_an_earlier_one_it_conflicts_with(sandwich):
    d = sandwich.domain
    first = Evidence("demonstration", True, obj=d.parse_object("small yellow triangle"))
    color_yes = Evidence("feature", True, attribute=COLOR)
    learner = _observed(sandwich, 1, first, color_yes)
    new = Evidence("demonstration", True, obj=d.parse_object("large red circle"))  # shares no value
    with pytest.raises(ContradictionError):
        learner.observe(1, new)
    rebuilt = get_policy("rebuild").resolve(learner, 1, new, "it contradicts")
    # the new demonstration stands; "color matters" stays, as the new one fits it
    assert rebuilt.learner.spaces[1].hypotheses() == [Criteria.from_mapping(d, {"color": "red"}), Criteria.from_mapping(
        d, {"color": "red", "size": "large"}), Criteria.from_mapping(d, {"color": "red", "shape": "circle"}),
        Criteria.from_mapping(d, {"color": "red", "size": "large", "shape": "circle"})]
    assert rebuilt.learner.evidence[1] == (color_yes, new)
    assert rebuilt.note == "it contradicts; rebuilt, dropping 1 earlier demonstration"
    older = get_policy("rebuild", "older").resolve(learner, 1, new, "it contradicts")
    assert older.learner.evidence[1] == (first, color_yes)  # the rule before the option: the first stands


def test_a_new_answer_that_conflicts_with_the_demonstrations_is_the_one_dropped(sandwich):
    d = sandwich.domain
    learner = _observed(sandwich, 1, Evidence("demonstration", True, obj=d.parse_object("small yellow triangle")),
                        Evidence("demonstration", True, obj=d.parse_object("small yellow square")))
    shape_yes = Evidence("feature", True, attribute=SHAPE)  # the two shapes differ: it cannot matter
    with pytest.raises(ContradictionError):
        learner.observe(1, shape_yes)
    rebuilt = get_policy("rebuild").resolve(learner, 1, shape_yes, "it contradicts")
    assert rebuilt.learner.spaces[1].size == learner.spaces[1].size
    assert rebuilt.note == "it contradicts; rebuilt, dropping the new answer, which conflicts with the demonstrations"


def test_only_verify_asks_for_checking_demonstrations():
    assert not get_policy("none").wants_check(0, False)
    assert not get_policy("rebuild").wants_check(0, True)
    verify = get_policy("verify")
    assert verify.wants_check(0, False)  # always one check before stopping
    assert not verify.wants_check(1, False)  # the last check found nothing: stop
    assert verify.wants_check(1, True)
    assert not verify.wants_check(MAX_VERIFY_DEMOS, True)


def test_rebuild_keeps_the_assumed_teacher_error_and_weighs_the_answers_again(sandwich):
    # Two demonstrations that share no value contradict even with soft answers; the rebuilt space
    # must still weigh answers (ε = 0.2), not turn the earlier "no" into a hard deletion.
    d = sandwich.domain
    learner = Learner.start(sandwich, Options(teacher_error=0.2))
    demo_a = Evidence("demonstration", True, obj=d.parse_object("large blue rectangle"))
    soft_no = Evidence("label", False, obj=d.parse_object("small red rectangle", id=2))
    demo_b = Evidence("demonstration", True, obj=d.parse_object("small green circle"))
    for ev in (demo_a, soft_no):
        learner, _ = learner.observe(0, ev)
    assert learner.spaces[0].size == 7  # a soft answer deletes nothing
    with pytest.raises(ContradictionError):
        learner.observe(0, demo_b)
    older, _, dropped_older = rebuild(learner, 0, demo_b, newer_demo_wins=False)
    assert dropped_older == [demo_b]  # the rule before the demo_conflict option: the earlier one stands
    recovered, _, dropped = rebuild(learner, 0, demo_b)
    space = recovered.spaces[0]
    # The newer demonstration (b) stands over the one it conflicts with; b's space, weighed by the "no".
    assert space.teacher_error == 0.2 and dropped == [demo_a]
    assert recovered.evidence[0] == (soft_no, demo_b)
    weights = space.weights()
    assert space.size == 7 and abs(weights.sum() - 1) < 1e-12 and weights.max() > weights.min()


def test_the_rebuild_note_counts_an_executions_object_apart_from_the_answers(sandwich):
    d = sandwich.domain
    color_yes = Evidence("feature", True, attribute=COLOR)
    executed = Evidence("execution", True, obj=d.parse_object("small green circle"))
    learner = _observed(sandwich, 0, Evidence("demonstration", True, obj=d.parse_object("small green rectangle")),
                        color_yes, executed)
    new = Evidence("demonstration", True, obj=d.parse_object("large red rectangle"))  # only {shape} fits both
    with pytest.raises(ContradictionError):
        learner.observe(0, new)
    rebuilt = get_policy("rebuild").resolve(learner, 0, new, "it contradicts")
    assert rebuilt.learner.spaces[0].hypotheses() == [Criteria.from_mapping(d, {"shape": "rectangle"})]
    assert rebuilt.note == "it contradicts; rebuilt, dropping 1 earlier answer and the object of 1 earlier execution"


def test_rebuild_drops_only_contradicting_evidence_and_lets_a_broken_piece_raise(sandwich):
    # A label answer that names no object is a bug of whoever made it, not a contradiction: the
    # rebuild must not drop it silently (and so lose evidence) but let its error through.
    from altl.errors import AltlError

    d = sandwich.domain
    demo = Evidence("demonstration", True, obj=d.parse_object("small yellow triangle"))
    learner = _observed(sandwich, 1, demo, Evidence("feature", True, attribute=COLOR))
    broken = Evidence("label", True)  # no obj
    with pytest.raises(AltlError, match="names no object") as raised:
        rebuild(learner, 1, broken)
    assert not isinstance(raised.value, ContradictionError)
