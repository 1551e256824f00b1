"""Information gain of criteria queries (Eq. 1, Eq. 3) and the choice of the best ones."""

from __future__ import annotations

import math

import numpy as np
import pytest

from altl.learning.queries import Candidate, best_candidates, binary_entropy, feature_gain, label_gain

H13 = 0.918295834054489  # H(1/3) = log2 3 − 2/3, the paper's maximum gain in Table II


def test_entropy_of_one_third_is_the_papers_value():
    assert float(binary_entropy(1 / 3)) == pytest.approx(H13, abs=1e-15)
    assert float(binary_entropy(1 / 3)) == pytest.approx(math.log2(3) - 2 / 3, abs=1e-15)


def test_entropy_of_one_half_is_one_bit():
    assert float(binary_entropy(0.5)) == 1.0


def test_entropy_of_certain_outcomes_is_zero_not_nan():
    assert float(binary_entropy(0.0)) == 0.0
    assert float(binary_entropy(1.0)) == 0.0


def test_entropy_is_vectorised_and_symmetric():
    p = np.array([0.0, 0.25, 0.5, 0.75, 1.0])
    h = binary_entropy(p)
    h14 = 2 - 0.75 * math.log2(3)  # −¼ log2 ¼ − ¾ log2 ¾
    assert h.shape == (5,)
    assert h.tolist() == pytest.approx([0.0, h14, 1.0, h14, 0.0], abs=1e-15)


def test_label_gain_is_entropy_of_the_positive_vote_share():
    # |V| = 6: v+ = 0 and 6 are certain; 3 is an even split; 2 and 4 are a third.
    gains = label_gain(np.array([0, 2, 3, 4, 6]), 6)
    assert gains.tolist() == pytest.approx([0.0, H13, 1.0, H13, 0.0], abs=1e-15)


def test_feature_gain_is_entropy_of_the_constraining_share():
    # After one blocks demonstration each attribute is constrained by 4 of the 7 hypotheses.
    h47 = -(4 / 7) * math.log2(4 / 7) - (3 / 7) * math.log2(3 / 7)
    assert feature_gain(np.array([4, 4, 4]), 7).tolist() == pytest.approx([h47] * 3, abs=1e-15)
    assert feature_gain(np.array([0, 7, 1]), 7)[:2].tolist() == [0.0, 0.0]


def _c(gain: float, action: int = 0, object_id: int = 1) -> Candidate:
    return Candidate("label", action, gain, object_id=object_id)


def test_best_candidates_keeps_every_maximum():
    cands = [_c(0.5, object_id=1), _c(1.0, object_id=2), _c(1.0, action=1, object_id=3)]
    assert best_candidates(cands) == cands[1:]


def test_best_candidates_ties_two_sixths_and_one_third():
    # 2/6 of one committee and 1/3 of another are the same gain, however it was computed.
    a = float(label_gain(np.array([2]), 6)[0])
    b = float(feature_gain(np.array([1]), 3)[0])
    assert best_candidates([_c(a, object_id=1), _c(b, object_id=2), _c(0.5, object_id=3)]) == [
        _c(a, object_id=1),
        _c(b, object_id=2),
    ]


def test_best_candidates_ties_gains_that_differ_in_the_last_bit():
    # H(1/7) and H(6/7) are equal, but their float values differ by one unit in the last place.
    a = float(label_gain(np.array([1]), 7)[0])
    b = float(feature_gain(np.array([6]), 7)[0])
    assert a != b and a == pytest.approx(b, abs=1e-15)
    best = best_candidates([_c(a, object_id=1), _c(b, object_id=2)])
    assert [c.object_id for c in best] == [1, 2]


def test_best_candidates_separates_gains_beyond_the_tolerance():
    assert best_candidates([_c(1.0, object_id=1), _c(1.0 - 1e-6, object_id=2)]) == [_c(1.0)]


def test_best_candidates_of_nothing_is_nothing():
    assert best_candidates([]) == []
