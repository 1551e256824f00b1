"""The criteria posterior on the blocks space, against values worked out by hand with fractions.

The blocks domain orders its attributes ``color, size, shape`` (4, 2 and 4 values), so in a mask
bit 0 is the colour, bit 1 the size and bit 2 the shape of the first positive example. After the
demonstration "small green rectangle" the seven masks 1…7 are left:

    1 {green}  2 {small}  3 {green, small}  4 {rectangle}  5 {green, rectangle}
    6 {small, rectangle}  7 {green, small, rectangle}
"""

from __future__ import annotations

import math
from fractions import Fraction as F

import numpy as np
import pytest

from altl.core.domain import Criteria, SceneObject
from altl.errors import AltlError
from altl.learning.posterior import map_hypothesis, map_probability, probability, ranked
from altl.learning.priors import CriteriaPrior
from altl.learning.queries import answer_information
from altl.learning.version_space import VersionSpace

BLOCKS = (4, 2, 4)
COLOR, SIZE, SHAPE = 0, 1, 2
EPS = 0.1  # = 1/10 below


def H(p: float) -> float:
    """Binary entropy written out here, independently of the code under test."""
    return 0.0 if p in (0.0, 1.0) else -(p * math.log2(p) + (1 - p) * math.log2(1 - p))


@pytest.fixture
def obj(sandwich):
    return lambda text: sandwich.domain.parse_object(text)


@pytest.fixture
def crit(sandwich):
    return lambda **mapping: Criteria.from_mapping(sandwich.domain, mapping)


def by_mask(space: VersionSpace) -> dict[int, float]:
    return {int(m): float(w) for m, w in zip(space.masks, space.weights(), strict=True)}


def assert_weights(space: VersionSpace, expected: dict[int, F]) -> None:
    got = by_mask(space)
    assert set(got) == set(expected)
    for mask, p in expected.items():
        assert got[mask] == pytest.approx(float(p), abs=1e-15), mask


@pytest.fixture
def noisy(obj) -> VersionSpace:
    return VersionSpace(BLOCKS, teacher_error=EPS).with_positive(obj("small green rectangle"))


# -- soft answers ----------------------------------------------------------------------------------
def test_soft_feature_yes_weighs_constraining_masks_nine_to_one(noisy):
    # size matters: masks 2, 3, 6, 7 agree (× 9/10), masks 1, 4, 5 disagree (× 1/10); total 39/10
    space = noisy.with_feature(SIZE, True)
    assert space.size == 7  # nothing is deleted
    assert_weights(space, {2: F(9, 39), 3: F(9, 39), 6: F(9, 39), 7: F(9, 39), 1: F(1, 39), 4: F(1, 39), 5: F(1, 39)})


@pytest.fixture
def two_answers(noisy, obj) -> VersionSpace:
    # size matters (yes), then "can I use the small green circle?" no: it matches colour and size
    # (pattern 0b011), so masks 1, 2, 3 accept it (disagree with "no", × 1/10) and 4…7 reject it.
    # Weights × 100: 1:1·1  2:9·1  3:9·1  4:1·9  5:1·9  6:9·9  7:9·9, total 199.
    return noisy.with_feature(SIZE, True).with_label(obj("small green circle"), False)


def test_two_soft_answers_multiply_per_hypothesis(two_answers):
    assert_weights(two_answers, {1: F(1, 199), 2: F(9, 199), 3: F(9, 199), 4: F(9, 199), 5: F(9, 199),
                                 6: F(81, 199), 7: F(81, 199)})


def test_vote_probability_sums_the_accepting_weights(two_answers, obj):
    # large green rectangle: pattern 0b101, accepted by masks 1, 4, 5: (1 + 9 + 9)/199
    # small blue rectangle: pattern 0b110, accepted by 2, 4, 6: (9 + 9 + 81)/199
    probs = two_answers.vote_probabilities([obj("large green rectangle"), obj("small blue rectangle")])
    assert probs == pytest.approx([19 / 199, 99 / 199], abs=1e-15)


def test_feature_shares_sum_the_constraining_weights(two_answers):
    # colour: 1, 3, 5, 7 = 1 + 9 + 9 + 81;  size: 2, 3, 6, 7 = 180;  shape: 4, 5, 6, 7 = 180
    assert two_answers.feature_shares() == pytest.approx([100 / 199, 180 / 199, 180 / 199], abs=1e-15)


def test_noisy_label_gain_is_entropy_of_the_heard_answer_less_the_noise(two_answers, obj):
    p = 19 / 199
    heard = 0.9 * p + 0.1 * (1 - p)  # = 35.1/199
    gain = answer_information(two_answers.vote_probabilities([obj("large green rectangle")]), EPS)
    assert gain[0] == pytest.approx(H(heard) - H(0.1), abs=1e-12)
    assert gain[0] == pytest.approx(0.20310, abs=1e-5)  # H(0.17638) − H(0.1) = 0.67210 − 0.46900


def test_noisy_gain_of_a_certain_answer_is_zero_and_of_an_even_split_is_one_minus_h_eps():
    gains = answer_information(np.array([0.0, 1.0, 0.5]), 0.2)
    assert gains[0] == 0.0 and gains[1] == 0.0
    assert gains[2] == pytest.approx(1 - H(0.2), abs=1e-12)  # 0.27807 bits


def test_a_tie_at_the_top_means_no_learned_criteria(two_answers):
    assert map_probability(two_answers) == pytest.approx(81 / 199, abs=1e-15)
    assert map_hypothesis(two_answers) is None  # masks 6 and 7 tie


def test_third_answer_breaks_the_tie(two_answers, crit):
    # colour does not matter: 2, 4, 6 agree (× 9/10), 1, 3, 5, 7 disagree (× 1/10).
    # Weights × 1000: 1:1 2:81 3:9 4:81 5:9 6:729 7:81, total 991.
    space = two_answers.with_feature(COLOR, False)
    assert map_hypothesis(space) == crit(size="small", shape="rectangle")
    assert map_probability(space) == pytest.approx(729 / 991, abs=1e-15)
    assert probability(space, crit(color="green", size="small", shape="rectangle")) == pytest.approx(81 / 991)
    assert probability(space, crit(color="blue")) == 0.0  # excluded by the demonstration


def test_ranked_lists_most_probable_first_and_says_when_cut(two_answers, crit):
    r = ranked(two_answers.with_feature(COLOR, False), limit=3)
    assert [c for c, _ in r.items] == [
        crit(size="small", shape="rectangle"),
        crit(size="small"),  # 81, and before mask 4 (81) and 7 (81) in mask order
        crit(shape="rectangle"),
    ]
    assert [p for _, p in r.items] == pytest.approx([729 / 991, 81 / 991, 81 / 991])
    assert r.cut and r.total == 7
    assert not ranked(two_answers, limit=7).cut


def test_soft_answers_never_contradict(noisy, obj):
    # "size matters" and then "size does not matter", twice: a trusting learner would be empty
    space = noisy.with_feature(SIZE, True).with_feature(SIZE, False).with_label(obj("small green rectangle"), False)
    assert space.size == 7
    assert space.weights().sum() == pytest.approx(1.0, abs=1e-12)


def test_hard_evidence_still_deletes_and_keeps_the_weights_of_what_is_left(two_answers, obj):
    # an executed large green rectangle (pattern 0b101) keeps masks 1, 4, 5: weights 1, 9, 9 of 19
    space = two_answers.with_positive(obj("large green rectangle"))
    assert_weights(space, {1: F(1, 19), 4: F(9, 19), 5: F(9, 19)})


def test_without_teacher_error_a_label_answer_deletes(obj):
    space = VersionSpace(BLOCKS).with_positive(obj("small green rectangle"))
    space = space.with_label(obj("small green circle"), False)
    assert {int(m) for m in space.masks} == {4, 5, 6, 7}
    assert space.log_weights is None


def test_teacher_error_must_be_below_one_half():
    with pytest.raises(AltlError):
        VersionSpace(BLOCKS, teacher_error=0.5)


# -- the sparse prior ------------------------------------------------------------------------------
def test_sparse_prior_halves_the_weight_per_constraint_at_rho_one_third(obj):
    # μ = 1 over 3 attributes: ρ = 1/3, odds 1/2 per constraint. Masks × 4: k=1 → 4, k=2 → 2, k=3 → 1; total 19.
    prior = CriteriaPrior.named("sparse", 1.0, 3)
    assert prior.attribute_probability == pytest.approx(1 / 3)
    space = VersionSpace(BLOCKS, prior=prior).with_positive(obj("small green rectangle"))
    assert_weights(space, {1: F(4, 19), 2: F(4, 19), 4: F(4, 19), 3: F(2, 19), 5: F(2, 19), 6: F(2, 19), 7: F(1, 19)})
    assert map_probability(space) == pytest.approx(4 / 19)
    assert map_hypothesis(space) is None  # three one-attribute hypotheses tie
    # large green rectangle: accepted by 1, 4, 5 → (4 + 4 + 2)/19; colour constrained by 1, 3, 5, 7 → 9/19
    assert space.vote_probabilities([obj("large green rectangle")])[0] == pytest.approx(10 / 19)
    assert space.feature_shares()[COLOR] == pytest.approx(9 / 19)


def test_sparse_prior_before_any_demonstration(obj):
    # ρ = 1/3: each attribute "any" (2/3) or one value (1/3 each). Total Π(2/3 + k/3) − (2/3)^3
    # = 2 · 4/3 · 2 − 8/27 = 136/27; accepting one object: 1 − 8/27 = 19/27 → share 19/136.
    # Constraining colour: 4 · 1/3 · 4/3 · 2 = 32/9 → 32/9 ÷ 136/27 = 12/17.
    # Most probable single hypothesis: one constraint, 1/3 · (2/3)^2 = 4/27 → 4/136.
    space = VersionSpace(BLOCKS, prior=CriteriaPrior.named("sparse", 1.0, 3))
    assert space.vote_probabilities([obj("large green rectangle")])[0] == pytest.approx(19 / 136)
    assert space.feature_shares()[COLOR] == pytest.approx(12 / 17)
    assert map_probability(space) == pytest.approx(4 / 136)


def test_sparse_prior_is_uniform_when_it_expects_half_the_attributes_or_more():
    # μ = 2 of 3 attributes: ρ would be 2/3, capped at 1/2 = the uniform prior
    assert CriteriaPrior.named("sparse", 2.0, 3).is_uniform
    assert CriteriaPrior.named("sparse", 2.0, 16).attribute_probability == pytest.approx(1 / 8)


def test_sparse_prior_weight_falls_with_each_constraint():
    prior = CriteriaPrior.named("sparse", 2.0, 12)
    lw = prior.log_weights(np.array([0b1, 0b11, 0b111, 0b1111], dtype=np.uint32), 12)
    assert np.all(np.diff(lw) < 0)
    assert lw[1] - lw[0] == pytest.approx(math.log((1 / 6) / (5 / 6)))


def test_unknown_prior_is_refused():
    with pytest.raises(AltlError, match="unknown criteria prior"):
        CriteriaPrior.named("dense", 2.0, 3)


def test_weights_need_a_demonstration():
    with pytest.raises(AltlError, match="positive example"):
        VersionSpace(BLOCKS, teacher_error=EPS).with_feature(COLOR, True)


def test_unnamed_objects_work_as_well():
    space = VersionSpace((2, 2), teacher_error=EPS).with_positive(SceneObject((0, 0)))
    # masks 1 {a0}, 2 {a1}, 3 {a0, a1}; object (0, 1) matches a0 only: accepted by mask 1 alone
    space = space.with_label(SceneObject((0, 1)), True)  # × 9/10 for mask 1, × 1/10 for 2 and 3
    assert space.weights() == pytest.approx([9 / 11, 1 / 11, 1 / 11])
