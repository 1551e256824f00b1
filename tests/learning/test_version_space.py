"""The conjunctive version space: sizes, votes, updates and counts, against hand-worked values.

The blocks domain orders its attributes ``color, size, shape``, so in a mask bit 0 is the colour,
bit 1 the size and bit 2 the shape (of the first positive example).
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from altl.core.domain import Criteria, SceneObject
from altl.errors import AltlError, ContradictionError
from altl.learning.version_space import VersionSpace

BLOCKS = (4, 2, 4)  # color, size, shape
COLOR, SIZE, SHAPE = 0, 1, 2


@pytest.fixture(scope="module")
def domain(sandwich):
    return sandwich.domain


@pytest.fixture
def obj(domain):
    def make(text: str, id: int | None = None) -> SceneObject:
        return domain.parse_object(text, id=id)

    return make


def crit(domain, **mapping) -> Criteria:
    return Criteria.from_mapping(domain, mapping)


def masks(space: VersionSpace) -> set[int]:
    return {int(m) for m in space.masks}


# -- sizes -----------------------------------------------------------------------------------------
def test_full_blocks_space_has_74_hypotheses():
    assert VersionSpace(BLOCKS).size == 74


def test_full_space_with_empty_conjunction_has_product_of_k_plus_one():
    assert VersionSpace(BLOCKS, allow_empty=True).size == 5 * 3 * 5
    assert VersionSpace((3, 3, 3, 3, 3), allow_empty=True).size == 4**5


def test_one_positive_leaves_seven_blocks_hypotheses(obj):
    assert VersionSpace(BLOCKS).with_positive(obj("small green rectangle")).size == 7


@pytest.mark.parametrize("cards", [(2, 2), (4, 2, 4), (3, 5, 2, 4), (2,) * 8, (5,) * 12])
def test_one_positive_leaves_two_to_the_m_minus_one(cards):
    anchor = SceneObject(tuple(k - 1 for k in cards))
    assert VersionSpace(cards).with_positive(anchor).size == 2 ** len(cards) - 1
    assert VersionSpace(cards, allow_empty=True).with_positive(anchor).size == 2 ** len(cards)


def test_one_positive_keeps_every_nonempty_mask(obj):
    space = VersionSpace(BLOCKS).with_positive(obj("small green rectangle"))
    assert masks(space) == set(range(1, 8))
    assert space.anchor == (3, 0, 2)  # green, small, rectangle


def test_one_positive_with_empty_conjunction_keeps_mask_zero(obj):
    space = VersionSpace(BLOCKS, allow_empty=True).with_positive(obj("small green rectangle"))
    assert masks(space) == set(range(8))


# -- votes -----------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("probe", "votes"),
    [
        ("small green rectangle", 7),  # the example itself: every hypothesis accepts it
        ("small blue rectangle", 3),  # shares size and shape: {size}, {shape}, {size, shape}
        ("large green rectangle", 3),  # shares colour and shape
        ("large green square", 1),  # shares the colour only: {color}
        ("small red circle", 1),  # shares the size only
        ("large red circle", 0),  # shares nothing
    ],
)
def test_positive_votes_after_small_green_rectangle(obj, probe, votes):
    space = VersionSpace(BLOCKS).with_positive(obj("small green rectangle"))
    assert space.positive_votes([obj(probe)]).tolist() == [votes]


def test_positive_votes_are_vectorised_over_objects(obj):
    space = VersionSpace(BLOCKS).with_positive(obj("small green rectangle"))
    probes = [obj(t) for t in ("small blue rectangle", "large red circle", "large green square")]
    assert space.positive_votes(probes).tolist() == [3, 0, 1]
    assert space.positive_votes([]).tolist() == []


def test_votes_before_any_positive_count_each_attribute_any_or_own_value(obj):
    probes = [obj("small blue rectangle"), obj("large red circle")]
    assert VersionSpace(BLOCKS).positive_votes(probes).tolist() == [7, 7]
    assert VersionSpace(BLOCKS, allow_empty=True).positive_votes(probes).tolist() == [8, 8]


def test_votes_after_a_negative_count_only_the_survivors(obj):
    # "no" to the small blue rectangle leaves the masks that constrain the colour: {1, 3, 5, 7}.
    space = (
        VersionSpace(BLOCKS)
        .with_positive(obj("small green rectangle"))
        .with_negative(obj("small blue rectangle"))
    )
    # large green square shares only the colour: {color} accepts it, the other three do not.
    # small green circle shares colour and size: {color}, {color, size}.
    probes = [obj("large green square"), obj("small green circle"), obj("small green rectangle")]
    assert space.positive_votes(probes).tolist() == [1, 2, 4]


# -- updates ---------------------------------------------------------------------------------------
@pytest.fixture
def after_demo(obj):
    return VersionSpace(BLOCKS).with_positive(obj("small green rectangle"))


def test_negative_label_removes_accepting_hypotheses(after_demo, obj):
    # small blue rectangle matches size|shape = 0b110; the masks inside 0b110 accept it.
    space = after_demo.with_negative(obj("small blue rectangle"))
    assert masks(space) == {0b001, 0b011, 0b101, 0b111}


def test_negative_sharing_only_colour_keeps_everything_but_colour_alone(after_demo, obj):
    space = after_demo.with_negative(obj("large green square"))
    assert masks(space) == {0b010, 0b011, 0b100, 0b101, 0b110, 0b111}


def test_second_positive_keeps_only_the_shared_attributes(after_demo, obj):
    # large green rectangle shares colour and shape (0b101): keep the masks inside it.
    space = after_demo.with_positive(obj("large green rectangle"))
    assert masks(space) == {0b001, 0b100, 0b101}
    assert space.anchor == after_demo.anchor


def test_feature_yes_keeps_the_hypotheses_constraining_it(after_demo):
    assert masks(after_demo.with_feature(SIZE, True)) == {0b010, 0b011, 0b110, 0b111}


def test_feature_no_keeps_the_hypotheses_ignoring_it(after_demo):
    assert masks(after_demo.with_feature(SIZE, False)) == {0b001, 0b100, 0b101}


def test_feature_no_then_negative_keeps_the_masks_rejecting_it(after_demo, obj):
    # size ignored: {1, 4, 5}; small red rectangle matches size|shape = 0b110, so {shape} (4)
    # accepts it and a "no" removes it (a wrong answer: it takes the truth {shape} away).
    space = after_demo.with_feature(SIZE, False).with_negative(obj("small red rectangle"))
    assert masks(space) == {0b001, 0b101}


def test_two_feature_noes_leave_only_the_shape(after_demo, domain):
    space = after_demo.with_feature(SIZE, False).with_feature(COLOR, False)
    assert masks(space) == {0b100}
    assert space.hypotheses() == [crit(domain, shape="rectangle")]


def test_updates_return_new_spaces_and_leave_the_original_alone(after_demo, obj):
    before = after_demo.masks.copy()
    after_demo.with_negative(obj("small blue rectangle"))
    after_demo.with_feature(SHAPE, True)
    after_demo.with_positive(obj("large red rectangle"))
    assert np.array_equal(after_demo.masks, before)
    assert after_demo.size == 7


def test_masks_cannot_be_written_in_place(after_demo):
    with pytest.raises(ValueError):
        after_demo.masks[0] = 0


def _only_size(obj) -> VersionSpace:
    return (
        VersionSpace(BLOCKS)
        .with_positive(obj("small green rectangle"))
        .with_feature(COLOR, False)
        .with_feature(SHAPE, False)
    )


def test_only_size_left_is_one_hypothesis(obj, domain):
    assert _only_size(obj).hypotheses() == [crit(domain, size="small")]


@pytest.mark.parametrize(
    "update",
    [
        lambda s, o: s.with_feature(SIZE, False),
        lambda s, o: s.with_feature(COLOR, True),
        lambda s, o: s.with_positive(o("large green rectangle")),
        lambda s, o: s.with_negative(o("small red circle")),
    ],
    ids=["feature-no", "feature-yes", "positive", "negative"],
)
def test_contradicting_update_raises_and_leaves_space_untouched(obj, update):
    space = _only_size(obj)
    before = space.masks.copy()
    with pytest.raises(ContradictionError):
        update(space, obj)
    assert np.array_equal(space.masks, before)
    assert space.size == 1


def test_negative_of_the_example_itself_is_a_contradiction(after_demo, obj):
    with pytest.raises(ContradictionError):
        after_demo.with_negative(obj("small green rectangle"))


def test_negative_or_feature_before_any_positive_is_refused(obj):
    with pytest.raises(AltlError):
        VersionSpace(BLOCKS).with_negative(obj("small green rectangle"))
    with pytest.raises(AltlError):
        VersionSpace(BLOCKS).with_feature(SIZE, True)


# -- counts ----------------------------------------------------------------------------------------
def test_feature_counts_of_the_full_space():
    # j(color) = 4 colours x 3 size options x 5 shape options = 60; j(size) = 5 x 2 x 5 = 50.
    assert VersionSpace(BLOCKS).feature_counts().tolist() == [60, 50, 60]
    assert VersionSpace(BLOCKS, allow_empty=True).feature_counts().tolist() == [60, 50, 60]


def test_feature_counts_after_one_positive_are_half_of_two_to_the_m(after_demo):
    assert after_demo.feature_counts().tolist() == [4, 4, 4]


def test_feature_counts_after_updates(after_demo, obj):
    # {1, 3, 5, 7}: all constrain colour; 3 and 7 the size; 5 and 7 the shape.
    space = after_demo.with_negative(obj("small blue rectangle"))
    assert space.feature_counts().tolist() == [4, 2, 2]
    # {1, 5}: colour twice, size never, shape once.
    assert space.with_feature(SIZE, False).feature_counts().tolist() == [2, 0, 1]


# -- membership and reading ------------------------------------------------------------------------
def test_contains_before_any_positive(domain):
    assert VersionSpace(BLOCKS).contains(crit(domain, shape="rectangle"))
    assert not VersionSpace(BLOCKS).contains(Criteria())
    assert VersionSpace(BLOCKS, allow_empty=True).contains(Criteria())


def test_contains_after_updates(after_demo, obj, domain):
    assert after_demo.contains(crit(domain, shape="rectangle"))
    assert after_demo.contains(crit(domain, size="small", shape="rectangle"))
    assert not after_demo.contains(crit(domain, shape="circle"))  # not the example's value
    assert not after_demo.contains(Criteria())
    space = after_demo.with_negative(obj("small blue rectangle"))
    assert not space.contains(crit(domain, shape="rectangle"))
    assert space.contains(crit(domain, color="green"))
    assert space.contains(crit(domain, color="green", size="small", shape="rectangle"))


def test_hypotheses_after_one_positive_are_the_seven_conjunctions(after_demo, domain):
    got = {tuple(sorted(h.as_mapping(domain).items())) for h in after_demo.hypotheses()}
    values = {"color": "green", "size": "small", "shape": "rectangle"}
    want = {
        tuple(sorted((a, values[a]) for a in subset))
        for r in (1, 2, 3)
        for subset in itertools.combinations(values, r)
    }
    assert got == want


def test_hypotheses_round_trip_through_contains(after_demo, obj):
    space = after_demo.with_negative(obj("large green square"))
    hyps = space.hypotheses()
    assert len(hyps) == space.size == 6
    assert all(space.contains(h) for h in hyps)
    assert len(set(hyps)) == len(hyps)
    assert len(space.hypotheses(limit=2)) == 2


def test_hypotheses_before_any_positive_are_not_listed():
    assert VersionSpace(BLOCKS).hypotheses() == []


# -- property: a truthful teacher never removes the truth, and the bitmasks agree with dicts ---------
def _naive_space(cards, allow_empty):
    """Every hypothesis as a dict {attribute: value}, by brute force."""
    out = []
    for choice in itertools.product(*[[None, *range(k)] for k in cards]):
        h = {a: v for a, v in enumerate(choice) if v is not None}
        if h or allow_empty:
            out.append(h)
    return out


def _naive_accepts(h: dict[int, int], codes) -> bool:
    return all(codes[a] == v for a, v in h.items())


@st.composite
def worlds(draw):
    cards = draw(st.lists(st.integers(2, 5), min_size=2, max_size=6))
    m = len(cards)
    allow_empty = draw(st.booleans())
    truth = {}
    for a, k in enumerate(cards):
        if draw(st.booleans()):
            truth[a] = draw(st.integers(0, k - 1))
    if not truth and not allow_empty:
        a = draw(st.integers(0, m - 1))
        truth[a] = draw(st.integers(0, cards[a] - 1))

    def any_object():
        return tuple(draw(st.integers(0, k - 1)) for k in cards)

    def positive():
        codes = list(any_object())
        for a, v in truth.items():
            codes[a] = v
        return tuple(codes)

    def negative():
        codes = list(any_object())
        a = draw(st.sampled_from(sorted(truth)))
        codes[a] = draw(st.sampled_from([v for v in range(cards[a]) if v != truth[a]]))
        return tuple(codes)

    kinds = ["pos", "feat"] + (["neg"] if truth else [])
    steps = [("pos", positive())]
    for _ in range(draw(st.integers(0, 8))):
        kind = draw(st.sampled_from(kinds))
        if kind == "pos":
            steps.append(("pos", positive()))
        elif kind == "neg":
            steps.append(("neg", negative()))
        else:
            a = draw(st.integers(0, m - 1))
            steps.append(("feat", a, a in truth))
    probes = [any_object() for _ in range(draw(st.integers(1, 6)))] + [positive()]
    return tuple(cards), allow_empty, truth, steps, probes


def _check_against_naive(space, naive, probes):
    assert space.size == len(naive)
    objs = [SceneObject(p) for p in probes]
    want_votes = [sum(_naive_accepts(h, p) for h in naive) for p in probes]
    assert space.positive_votes(objs).tolist() == want_votes
    want_counts = [sum(a in h for h in naive) for a in range(len(space.cardinalities))]
    assert space.feature_counts().tolist() == want_counts


@settings(max_examples=80, deadline=None)
@given(worlds())
def test_truthful_evidence_keeps_the_truth_and_matches_naive_reference(world):
    cards, allow_empty, truth, steps, probes = world
    truth_criteria = Criteria(tuple(sorted(truth.items())))
    space = VersionSpace(cards, allow_empty)
    naive = _naive_space(cards, allow_empty)
    assert space.contains(truth_criteria)
    _check_against_naive(space, naive, probes)
    for step in steps:
        if step[0] == "pos":
            space = space.with_positive(SceneObject(step[1]))
            naive = [h for h in naive if _naive_accepts(h, step[1])]
        elif step[0] == "neg":
            space = space.with_negative(SceneObject(step[1]))
            naive = [h for h in naive if not _naive_accepts(h, step[1])]
        else:
            _, a, relevant = step
            space = space.with_feature(a, relevant)
            naive = [h for h in naive if (a in h) == relevant]
        assert space.contains(truth_criteria)
        _check_against_naive(space, naive, probes)
    got = {tuple(h.terms) for h in space.hypotheses()}
    assert got == {tuple(sorted(h.items())) for h in naive}
