"""Query types and the information gain of criteria queries, as pure functions (bits)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

QueryKind = Literal["label", "feature", "demo"]

GAIN_TIE_TOLERANCE = 1e-9  # gains closer than this count as equal (2/6 and 1/3 differ in the last bit)
# Under assumed teacher error a gain below this counts as no information: H(p̃) − H(ε) of an answer the
# posterior is all but sure of is two nearly equal entropies, rounding (~1e-16 bits) long before it is 0.
NO_INFORMATION = GAIN_TIE_TOLERANCE


def binary_entropy(p: np.ndarray | float) -> np.ndarray:
    """``H(p) = −p log2 p − (1−p) log2 (1−p)``, with ``H(0) = H(1) = 0``."""
    p = np.asarray(p, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        h = -(p * np.log2(p) + (1 - p) * np.log2(1 - p))
    return np.where((p <= 0) | (p >= 1), 0.0, h)


def label_gain(positive_votes: np.ndarray, size: int) -> np.ndarray:
    """Eq. 1: vote entropy of the committee for each object, in bits."""
    return binary_entropy(np.asarray(positive_votes) / size)


def feature_gain(constraining: np.ndarray, size: int) -> np.ndarray:
    """Eq. 3: entropy of "does f matter" over the committee for each attribute, in bits."""
    return binary_entropy(np.asarray(constraining) / size)


def answer_information(p_yes: np.ndarray, teacher_error: float) -> np.ndarray:
    """Expected information of a yes/no answer about the criteria, in bits, under answer noise.

    ``p_yes`` is the posterior probability that the truthful answer is "yes" (``p(o)`` for a label
    query, ``j(f)`` for a feature query). The teacher flips an answer with probability ``ε``, so
    "yes" is heard with probability ``p̃ = (1 − ε)·p + ε·(1 − p)``, and what the answer tells
    about the hypothesis is ``H(p̃) − H(ε)`` (the mutual information of hypothesis and answer).
    With ``ε = 0`` this is exactly Eq. 1 / Eq. 3: ``H(p)``.
    """
    p = np.asarray(p_yes, dtype=float)
    if teacher_error == 0:
        return binary_entropy(p)
    heard = (1 - teacher_error) * p + teacher_error * (1 - p)
    # At p = 0 or 1 the two entropies are equal but for rounding, which must not make a gain < 0.
    noise = -(teacher_error * math.log2(teacher_error) + (1 - teacher_error) * math.log2(1 - teacher_error))
    return np.maximum(binary_entropy(heard) - noise, 0.0)


@dataclass(frozen=True)
class Candidate:
    """A criteria query the learner could ask.

    Attributes:
        kind: ``label`` ("can I use object o for a_i?") or ``feature`` ("does f matter for a_i?").
        action: index of the action, in execution order.
        gain: information gain in bits (Eq. 1 or Eq. 3; under assumed answer noise, the expected
            information of the answer, ``answer_information``).
        object_id: the object asked about (label), or the object the feature query is phrased
            about (feature; ``None`` when no scene object carries the value).
        attribute: the attribute index (feature queries).
        value: the value index of that attribute the action's examples share (feature queries).
    """

    kind: QueryKind
    action: int
    gain: float
    object_id: int | None = None
    attribute: int | None = None
    value: int | None = None


def best_candidates(candidates: list[Candidate]) -> list[Candidate]:
    """The candidates whose gain equals the maximum (within ``GAIN_TIE_TOLERANCE``)."""
    if not candidates:
        return []
    top = max(c.gain for c in candidates)
    return [c for c in candidates if c.gain >= top - GAIN_TIE_TOLERANCE]
