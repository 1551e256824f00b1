"""The plain-Python assignment gives scipy's ``linear_sum_assignment`` answer, ties included."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from altl.learning.assignment import max_assignment


def _matrices(n: int) -> list[np.ndarray]:
    rng = np.random.default_rng(7)
    out = []
    for k in range(n):
        rows = int(rng.integers(1, 9))
        cols = int(rng.integers(rows, 14))
        if k % 3 == 0:
            out.append(rng.random((rows, cols)))
        elif k % 3 == 1:  # the learner's probabilities are often exactly 0, 1/2 or 1: many ties
            out.append(rng.choice([0.0, 0.5, 1.0], size=(rows, cols)))
        else:
            out.append(np.full((rows, cols), 0.7))
    return out


@pytest.mark.parametrize("m", _matrices(300))
def test_same_columns_as_scipy(m: np.ndarray) -> None:
    _, cols = linear_sum_assignment(m, maximize=True)
    assert max_assignment(m.tolist()) == cols.tolist()


def test_constant_matrix_gets_the_identity() -> None:
    assert max_assignment([[1.0] * 5] * 3) == [0, 1, 2]


def test_a_known_optimum() -> None:
    assert max_assignment([[0.9, 0.8, 0.0], [0.85, 0.1, 0.0]]) == [1, 0]


def test_empty_and_bad_input() -> None:
    assert max_assignment([]) == []
    with pytest.raises(ValueError, match="more rows"):
        max_assignment([[1.0], [2.0]])
    with pytest.raises(ValueError, match="finite"):
        max_assignment([[float("nan"), 1.0]])
