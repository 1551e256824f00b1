"""Rules of the criteria posterior that must hold for every sequence of answers.

The trusting learner (ε = 0) is checked against an independent brute-force version space written
here: every hypothesis of the full space as a dict ``{attribute: value}``, filtered answer by answer.
"""

from __future__ import annotations

import itertools
import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from altl.core.domain import Criteria, SceneObject
from altl.errors import ContradictionError
from altl.learning.posterior import map_hypothesis, map_probability, probability
from altl.learning.priors import CriteriaPrior
from altl.learning.queries import answer_information, label_gain
from altl.learning.version_space import VersionSpace

seeds = st.integers(0, 2**32 - 1)


def random_cards(rng: np.random.Generator) -> tuple[int, ...]:
    return tuple(int(k) for k in rng.integers(2, 5, size=int(rng.integers(2, 6))))


def random_object(rng: np.random.Generator, cards: tuple[int, ...]) -> SceneObject:
    return SceneObject(tuple(int(rng.integers(k)) for k in cards))


def random_truth(rng: np.random.Generator, cards: tuple[int, ...]) -> Criteria:
    k = int(rng.integers(1, len(cards) + 1))
    attrs = sorted(int(a) for a in rng.choice(len(cards), size=k, replace=False))
    return Criteria(tuple((a, int(rng.integers(cards[a]))) for a in attrs))


def object_meeting(rng: np.random.Generator, cards: tuple[int, ...], truth: Criteria) -> SceneObject:
    fixed = dict(truth.terms)
    return SceneObject(tuple(fixed.get(a, int(rng.integers(k))) for a, k in enumerate(cards)))


# -- the brute-force reference ---------------------------------------------------------------------
def full_space(cards: tuple[int, ...]) -> list[dict[int, int]]:
    choices = [[None, *range(k)] for k in cards]
    return [{a: v for a, v in enumerate(combo) if v is not None} for combo in itertools.product(*choices)
            if any(v is not None for v in combo)]


def accepts(h: dict[int, int], o: SceneObject) -> bool:
    return all(o.codes[a] == v for a, v in h.items())


def as_criteria(h: dict[int, int]) -> Criteria:
    return Criteria(tuple(sorted(h.items())))


def brute_entropy(p: float) -> float:
    return 0.0 if p in (0.0, 1.0) else -(p * math.log2(p) + (1 - p) * math.log2(1 - p))


@settings(max_examples=60, deadline=None)
@given(seed=seeds, sparse=st.booleans())
def test_trusting_learner_keeps_the_same_masks_votes_and_gains_as_brute_force(seed, sparse):
    rng = np.random.default_rng(seed)
    cards = random_cards(rng)
    prior = CriteriaPrior.named("sparse" if sparse else "uniform", 1.0, len(cards))
    first = random_object(rng, cards)
    space = VersionSpace(cards, prior=prior).with_positive(first)
    hyps = [h for h in full_space(cards) if accepts(h, first)]
    probes = [random_object(rng, cards) for _ in range(5)]
    for _ in range(int(rng.integers(0, 8))):
        if rng.random() < 0.5:
            o, yes = random_object(rng, cards), bool(rng.random() < 0.5)
            kept = [h for h in hyps if accepts(h, o) == yes]
            update = lambda s, o=o, yes=yes: s.with_label(o, yes)  # noqa: E731
        else:
            a, yes = int(rng.integers(len(cards))), bool(rng.random() < 0.5)
            kept = [h for h in hyps if (a in h) == yes]
            update = lambda s, a=a, yes=yes: s.with_feature(a, yes)  # noqa: E731
        if not kept:
            with pytest.raises(ContradictionError):
                update(space)
            continue
        space, hyps = update(space), kept
        assert {c.terms for c in space.hypotheses()} == {as_criteria(h).terms for h in hyps}
        assert space.size == len(hyps)
        votes = [sum(accepts(h, o) for h in hyps) for o in probes]
        counts = [sum(a in h for h in hyps) for a in range(len(cards))]
        assert space.positive_votes(probes).tolist() == votes
        assert space.feature_counts().tolist() == counts
        if not sparse:  # the uniform posterior is today's committee, to the last bit
            probs = space.vote_probabilities(probes)
            assert probs.tolist() == [v / len(hyps) for v in votes]
            assert answer_information(probs, 0.0).tolist() == label_gain(np.array(votes), len(hyps)).tolist()
            assert answer_information(space.feature_shares(), 0.0).tolist() == pytest.approx(
                [brute_entropy(c / len(hyps)) for c in counts], abs=1e-12)
            assert map_probability(space) == 1 / len(hyps)
            assert (map_hypothesis(space) is not None) == (len(hyps) == 1)


def likelihood(agrees: bool) -> Fraction:
    return Fraction(9, 10) if agrees else Fraction(1, 10)


@settings(max_examples=60, deadline=None)
@given(seed=seeds, sparse=st.booleans())
def test_noisy_posterior_matches_exact_fractions(seed, sparse):
    # The reference: every hypothesis of the full space with an exact weight, ρ^k (1 − ρ)^(m − k)
    # for the sparse prior (μ = 1: ρ = 1/m) or 1, each answer multiplying by 9/10 or 1/10.
    rng = np.random.default_rng(seed)
    cards = random_cards(rng)
    m = len(cards)
    rho = Fraction(1, m) if sparse and m > 2 else Fraction(1, 2)
    prior = CriteriaPrior.named("sparse" if sparse else "uniform", 1.0, m)
    first = random_object(rng, cards)
    space = VersionSpace(cards, teacher_error=0.1, prior=prior).with_positive(first)
    ref = {as_criteria(h).terms: (h, rho ** len(h) * (1 - rho) ** (m - len(h)))
           for h in full_space(cards) if accepts(h, first)}
    probes = [random_object(rng, cards) for _ in range(4)]
    for _ in range(int(rng.integers(1, 10))):
        if rng.random() < 0.5:
            o, yes = random_object(rng, cards), bool(rng.random() < 0.5)
            space = space.with_label(o, yes)
            ref = {t: (h, w * likelihood(accepts(h, o) == yes)) for t, (h, w) in ref.items()}
        else:
            a, yes = int(rng.integers(m)), bool(rng.random() < 0.5)
            space = space.with_feature(a, yes)
            ref = {t: (h, w * likelihood((a in h) == yes)) for t, (h, w) in ref.items()}
    total = sum(w for _, w in ref.values())
    got = dict(zip((c.terms for c in space.hypotheses()), space.weights(), strict=True))
    assert set(got) == set(ref)
    for terms, (_, w) in ref.items():
        assert got[terms] == pytest.approx(float(w / total), rel=1e-9, abs=1e-15)
    votes = [float(sum(w for h, w in ref.values() if accepts(h, o)) / total) for o in probes]
    assert space.vote_probabilities(probes) == pytest.approx(votes, rel=1e-9, abs=1e-15)
    shares = [float(sum(w for h, w in ref.values() if a in h) / total) for a in range(m)]
    assert space.feature_shares() == pytest.approx(shares, rel=1e-9, abs=1e-15)
    assert map_probability(space) == pytest.approx(float(max(w for _, w in ref.values()) / total), rel=1e-9)


@settings(max_examples=80, deadline=None)
@given(seed=seeds, eps=st.floats(0.01, 0.45), sparse=st.booleans())
def test_the_truth_keeps_positive_weight_whatever_the_answers(seed, eps, sparse):
    rng = np.random.default_rng(seed)
    cards = random_cards(rng)
    truth = random_truth(rng, cards)
    prior = CriteriaPrior.named("sparse" if sparse else "uniform", 1.0, len(cards))
    space = VersionSpace(cards, teacher_error=eps, prior=prior).with_positive(object_meeting(rng, cards, truth))
    for _ in range(int(rng.integers(1, 40))):
        r = rng.random()
        if r < 0.1:  # hard evidence of an object the truth accepts (an executed, accepted object)
            space = space.with_positive(object_meeting(rng, cards, truth))
        elif r < 0.55:  # any answer, truthful or not
            space = space.with_label(random_object(rng, cards), bool(rng.random() < 0.5))
        else:
            space = space.with_feature(int(rng.integers(len(cards))), bool(rng.random() < 0.5))
        assert space.contains(truth)
        assert probability(space, truth) > 0
        assert abs(space.weights().sum() - 1.0) <= 1e-12
        assert np.all(np.isfinite(space.log_weights if space.log_weights is not None else space.weights()))


@settings(max_examples=60, deadline=None)
@given(seed=seeds, sparse=st.booleans())
def test_a_truthful_teacher_never_removes_the_truth_from_a_trusting_learner(seed, sparse):
    rng = np.random.default_rng(seed)
    cards = random_cards(rng)
    truth = random_truth(rng, cards)
    prior = CriteriaPrior.named("sparse" if sparse else "uniform", 1.0, len(cards))
    space = VersionSpace(cards, prior=prior).with_positive(object_meeting(rng, cards, truth))
    for _ in range(int(rng.integers(1, 30))):
        if rng.random() < 0.5:
            o = random_object(rng, cards)
            space = space.with_label(o, truth.accepts(o))
        else:
            a = int(rng.integers(len(cards)))
            space = space.with_feature(a, truth.constrains(a))
        assert space.contains(truth)
        assert abs(space.weights().sum() - 1.0) <= 1e-12


# -- a small simulated check ----------------------------------------------------------------------
def greedy_noisy_run(seed: int, noise: float, stop: float) -> bool:
    """One 3-attribute action (the blocks sizes) and its 32 possible objects: a demonstration,
    then the highest-information query, answered wrongly with probability ``noise``, until the
    most probable hypothesis reaches ``stop``. Whether that hypothesis is the truth."""
    rng = np.random.default_rng(seed)
    cards = (4, 2, 4)
    truth = random_truth(rng, cards)
    pool = [SceneObject(c) for c in itertools.product(*(range(k) for k in cards))]
    space = VersionSpace(cards, teacher_error=noise).with_positive(object_meeting(rng, cards, truth))
    for _ in range(200):
        if map_probability(space) >= stop:
            break
        label = answer_information(space.vote_probabilities(pool), noise)
        feature = answer_information(space.feature_shares(), noise)
        flip = rng.random() < noise
        if label.max() >= feature.max():
            o = pool[int(np.argmax(label))]
            space = space.with_label(o, truth.accepts(o) != flip)
        else:
            a = int(np.argmax(feature))
            space = space.with_feature(a, truth.constrains(a) != flip)
    return map_hypothesis(space) == truth


def test_ten_percent_flipped_answers_recover_the_truth_in_most_seeds():
    correct = sum(greedy_noisy_run(seed, 0.1, 0.95) for seed in range(100))
    assert correct >= 85  # the stop rule promises 95 % when the noise is modelled right
