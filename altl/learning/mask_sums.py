"""Sums over one action's criteria masks and their posterior weights, as pure functions over arrays.

Hypotheses are bitmasks (see ``version_space``); their posterior is held as unnormalised natural
log-weights beside them, so that hundreds of noisy answers never underflow. Every function here
takes the weights already normalised (``normalise``), or none: then each mask counts 1, which is
the paper's committee of equal votes, summed exactly in integers.
"""

from __future__ import annotations

import math

import numpy as np


def match_patterns(codes: list[tuple[int, ...]], anchor: tuple[int, ...]) -> np.ndarray:
    """For each object's value codes, the bitmask of the attributes where it has the anchor's value."""
    # Integer bit sums in Python: a scene is a dozen objects of a few attributes, for which building
    # numpy arrays costs more than the sums (the masks are the same integers either way).
    bits = [1 << a for a in range(len(anchor))]
    pairs = list(zip(bits, anchor, strict=True))
    return np.array([sum(bit for (bit, want), got in zip(pairs, code, strict=True) if got == want)
                     for code in codes], dtype=np.uint32)


def normalise(log_weights: np.ndarray) -> np.ndarray:
    """Probabilities from unnormalised log-weights: ``exp(lw − max)``, divided by their sum."""
    w = np.exp(log_weights - log_weights.max())
    return w / w.sum()


def soft_update(log_weights: np.ndarray, agrees: np.ndarray, teacher_error: float) -> np.ndarray:
    """Weigh one answer the teacher gets wrong with probability ``teacher_error`` (ε > 0).

    A hypothesis that agrees with the answer is multiplied by ``1 − ε``, one that disagrees by ``ε``.
    """
    return log_weights + np.where(agrees, math.log1p(-teacher_error), math.log(teacher_error))


def subset_sums(masks: np.ndarray, m: int, weights: np.ndarray | None = None) -> np.ndarray:
    """``c[s]`` = total weight (count, without ``weights``) of the masks that are subsets of ``s``.

    A subset-sum ("zeta") transform over all ``2^m`` attribute patterns: ``m·2^m`` adds, after
    which the weight accepting any object is one look-up of its match pattern.
    """
    if weights is None:
        c = np.zeros(1 << m, dtype=np.int32)
        c[masks] = 1
    else:
        c = np.zeros(1 << m, dtype=np.float64)
        c[masks] = weights  # masks are distinct, so no two weights land on one pattern
    for bit in range(m):
        view = c.reshape(-1, 2, 1 << bit)
        view[:, 1, :] += view[:, 0, :]
    c.setflags(write=False)
    return c


def disjoint_sums(masks: np.ndarray, misses: np.ndarray, weights: np.ndarray | None = None) -> np.ndarray:
    """For each ``miss``: the total weight (count, without ``weights``) of masks sharing no bit with it."""
    out = np.empty(misses.size, dtype=np.int64 if weights is None else np.float64)
    # Chunked so that a 65535 x 32 problem does not build one huge temporary.
    step = max(1, 2_000_000 // max(1, masks.size))
    for start in range(0, misses.size, step):
        block = misses[start : start + step]
        disjoint = (block[:, None] & masks[None, :]) == 0
        if weights is None:
            out[start : start + step] = np.count_nonzero(disjoint, axis=1)
        else:
            out[start : start + step] = disjoint @ weights
    return out


def feature_sums(masks: np.ndarray, m: int, weights: np.ndarray | None = None) -> np.ndarray:
    """For each attribute: the total weight (count, without ``weights``) of the masks constraining it."""
    if weights is None:
        return np.array([np.count_nonzero(masks & np.uint32(1 << a)) for a in range(m)], dtype=np.int64)
    # One boolean pass per attribute: faster than an (n × m) bit matrix and a product.
    return np.array([weights[(masks & np.uint32(1 << a)) != 0].sum() for a in range(m)], dtype=np.float64)
