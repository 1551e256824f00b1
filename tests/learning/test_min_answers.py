"""min_answers: the fewest truthful answers isolating the truth, against a brute force written here."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from altl.core.domain import Criteria, SceneObject
from altl.core.options import Options
from altl.learning.learner import Evidence, Learner
from altl.learning.min_answers import demonstrated_space, fewest_answers, min_answers
from altl.learning.version_space import VersionSpace


def all_criteria(cards: tuple[int, ...]) -> list[Criteria]:
    """Every conjunction (an attribute is "any" or one value), the all-"any" one left out."""
    out = []
    for choice in itertools.product(*[range(-1, k) for k in cards]):
        terms = tuple((a, v) for a, v in enumerate(choice) if v >= 0)
        if terms:
            out.append(Criteria(terms))
    return out


def brute_force(cards, demos, truth, scene) -> int:
    """The smallest number of (label or feature) queries whose truthful answers leave only ``truth``
    among the conjunctions that accept every demonstration: every subset, smallest first."""
    left = [h for h in all_criteria(cards) if all(h.accepts(d) for d in demos)]
    queries = [("label", o) for o in scene] + [("feature", a) for a in range(len(cards))]

    def answer(h: Criteria, q) -> bool:
        return h.accepts(q[1]) if q[0] == "label" else h.constrains(q[1])

    for n in range(len(queries) + 1):
        for subset in itertools.combinations(queries, n):
            if all(h == truth or any(answer(h, q) != answer(truth, q) for q in subset) for h in left):
                return n
    raise AssertionError("the feature queries alone always isolate the truth")


def random_case(rng: np.random.Generator, m: int, n_objects: int, n_demos: int):
    cards = tuple(int(k) for k in rng.integers(2, 4, size=m))
    k = int(rng.integers(1, m + 1))
    attrs = sorted(rng.choice(m, size=k, replace=False).tolist())
    truth = Criteria(tuple((a, int(rng.integers(cards[a]))) for a in attrs))

    def obj(accepted: bool) -> SceneObject:
        codes = [int(rng.integers(c)) for c in cards]
        if accepted:
            for a, v in truth.terms:
                codes[a] = v
        return SceneObject(tuple(codes))

    demos = [obj(True) for _ in range(n_demos)]
    scene = [obj(n == 0).with_id(n + 1) for n in range(n_objects)]
    return cards, demos, truth, scene


def space_of(cards, demos) -> VersionSpace:
    space = VersionSpace(cards)
    for d in demos:
        space = space.with_positive(d)
    return space


@pytest.mark.parametrize("seed", range(40))
def test_fewest_answers_equals_an_exhaustive_search(seed):
    rng = np.random.default_rng(seed)
    cards, demos, truth, scene = random_case(rng, m=int(rng.integers(2, 6)), n_objects=int(rng.integers(1, 6)),
                                             n_demos=int(rng.integers(1, 3)))
    assert fewest_answers(space_of(cards, demos), truth, scene) == brute_force(cards, demos, truth, scene)


def test_a_truth_of_every_attribute_needs_a_question_per_attribute_without_helpful_objects():
    # Three binary attributes, the truth constrains all three; the only object is rejected on one
    # attribute, so "no" to it rules out only the masks inside its match pattern.
    cards = (2, 2, 2)
    demo = SceneObject((0, 0, 0))
    truth = Criteria(((0, 0), (1, 0), (2, 0)))
    # Without objects: one feature answer per attribute ("yes" to each of the three).
    assert fewest_answers(space_of(cards, [demo]), truth, []) == 3
    # An object differing only in the last attribute: "no" rules out every mask without it, so
    # "yes" to features 0 and 1 and "no" to the object (or "yes" to feature 2) — still three.
    assert fewest_answers(space_of(cards, [demo]), truth, [SceneObject((0, 0, 1), id=1)]) == 3


def test_one_yes_can_isolate_a_one_attribute_truth():
    # Truth {a0}: an object agreeing with the demonstration on a0 only, "yes", rules out every
    # mask that constrains a1 or a2 — what is left is {a0} alone.
    cards = (2, 2, 2)
    space = space_of(cards, [SceneObject((0, 0, 0))])
    assert fewest_answers(space, Criteria(((0, 0),)), [SceneObject((0, 1, 1), id=1)]) == 1
    assert brute_force(cards, [SceneObject((0, 0, 0))], Criteria(((0, 0),)), [SceneObject((0, 1, 1), id=1)]) == 1


def test_nothing_is_needed_once_one_hypothesis_is_left_and_nothing_is_known_before_a_demonstration():
    cards = (2, 2)
    assert fewest_answers(VersionSpace(cards), Criteria(((0, 0),)), []) is None
    space = space_of(cards, [SceneObject((0, 0)), SceneObject((0, 1))])  # a1 differs: only {a0}
    assert space.size == 1
    assert fewest_answers(space, Criteria(((0, 0),)), []) == 0
    assert fewest_answers(space, Criteria(((0, 1),)), []) is None  # excluded by the demonstrations


def test_min_answers_sums_the_actions_and_ignores_everything_but_demonstrations(coffee):
    rng = np.random.default_rng(3)
    learner = Learner.start(coffee, Options())
    truths = [a.criteria for a in coffee.actions]
    scene = [coffee.domain.random_object(rng, id=n + 1) for n in range(4)]
    assert min_answers(learner, truths, scene) is None  # no demonstration yet
    demos = [coffee.domain.random_object(rng, fixed=t.as_mapping(coffee.domain)) for t in truths]
    for i, d in enumerate(demos):
        learner, _ = learner.observe(i, Evidence("demonstration", True, obj=d))
    before = min_answers(learner, truths, scene)
    cards = tuple(len(v) for _, v in coffee.domain.attributes)
    assert before == sum(brute_force(cards, [d], t, scene) for d, t in zip(demos, truths, strict=True))
    # A truthful answer is not a demonstration: the count is what the run could have done from the start.
    learner, _ = learner.observe(0, Evidence("feature", True, attribute=1))
    assert min_answers(learner, truths, scene) == before


def test_the_usable_scene_promise_counts_and_a_broken_one_is_left_out():
    cards = (2, 2, 2)
    demo = SceneObject((0, 0, 0))
    space = VersionSpace(cards)
    # A scene whose only object differs from the demonstration in a0: every mask with a0 accepts nothing.
    scene = [SceneObject((1, 0, 0), id=1)]
    promised = demonstrated_space(space, [Evidence("demonstration", True, obj=demo), Evidence.usable_scene(scene)])
    assert sorted(h.terms for h in promised.hypotheses()) == [((1, 0),), ((1, 0), (2, 0)), ((2, 0),)]
    broken = [SceneObject((1, 1, 1), id=1)]  # accepted by no mask at all
    kept = demonstrated_space(space, [Evidence("demonstration", True, obj=demo), Evidence.usable_scene(broken)])
    assert kept.size == 7


def test_a_demonstration_after_the_last_answer_counts_when_it_finished_what_the_answers_left():
    cards, space = (2, 2, 2), VersionSpace((2, 2, 2))
    first, late = Evidence("demonstration", True, obj=SceneObject((0, 0, 0))), \
        Evidence("demonstration", True, obj=SceneObject((0, 1, 1)))
    matters = Evidence("feature", True, attribute=0)  # leaves {a0} with or without a1, a2: 4 hypotheses
    finished = demonstrated_space(space, [first, matters, late])  # the late one rules out all but {a0}
    assert [h.terms for h in finished.hypotheses()] == [((0, 0),)]
    truth = Criteria(((0, 0),))
    # the run asked one question, so the fewest must not be more (it was 2 counting the first demonstration alone)
    assert fewest_answers(finished, truth, []) == 0
    assert brute_force(cards, [first.obj], truth, []) == 2
    # once the answers had isolated the truth, a later demonstration told them nothing: not counted
    isolated = [first, matters, Evidence("feature", False, attribute=1), Evidence("feature", False, attribute=2), late]
    assert demonstrated_space(space, isolated).size == 7


@pytest.mark.parametrize("width", [1, 8, 9, 12])
def test_distinct_rows_are_read_as_little_endian_bitsets_of_any_width(width):
    from altl.learning.min_answers import _row_sets

    ones = np.zeros((4, width), dtype=np.uint8)
    ones[0, 0] = 0b101  # queries 0 and 2
    ones[1, width - 1] = 0b10000000  # the last query of the row
    ones[2, 0] = 0b101  # the same as row 0: counted once
    assert _row_sets(ones) == {0b101, 1 << (8 * width - 1), 0}
