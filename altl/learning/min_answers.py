"""The fewest truthful answers that could have isolated an action's true criteria: an exact count.

Given the hypotheses the demonstrations known to a run's answers leave (``demonstrated_space``) and the queries the run
could ask (a label query about each scene object, a feature query about each attribute), a set of
queries isolates the truth when the truthful answers to them rule out every other hypothesis. The
fewest such queries is a hitting-set problem: each wrong hypothesis must be hit by one query whose
answer it gets wrong. It is solved exactly: the hypotheses are grouped by which queries rule them
out (a bitset over the queries), only the groups no other group's bitset lies inside are kept
(ruling those out rules out the rest), and a branch-and-bound search over which query hits the
group with the fewest choices finds the minimum.

This is a bound on what any strategy could have done in that run *knowing nothing more than the
learner*, answer by answer, had it guessed the questions right; no learner can attain it in
general, since it does not know the truth it would need to choose them.
"""

from __future__ import annotations

from collections.abc import Sequence
from contextlib import suppress
from functools import partial
from typing import TYPE_CHECKING

import numpy as np

from altl.core.domain import Criteria, SceneObject
from altl.errors import AltlError, ContradictionError
from altl.learning.evidence import Evidence
from altl.learning.version_space import VersionSpace

if TYPE_CHECKING:
    from altl.learning.learner import Learner


def demonstrated_space(space: VersionSpace, evidence: Sequence[Evidence]) -> VersionSpace:
    """The hypotheses of one action before any question: the demonstrations known to its criteria
    answers and, when it was given and still holds, the usable-scene promise (``space`` only lends its
    attributes, prior and ε). Known to the answers are the demonstrations before the action's last
    label or feature answer, and one after it that still ruled hypotheses out (a demonstration query
    that finished what the answers left); not one that told nothing new (``verify``'s check, a
    demonstration query once the action was learned). An action without criteria answers keeps all."""
    asked = [k for k, e in enumerate(evidence) if e.cause in ("label", "feature")]
    last = asked[-1] if asked else len(evidence)
    out = told = space.restarted()  # ``told``: every piece in order, to see what a late one tells
    for k, e in enumerate(evidence):
        after = _applied(told, e)
        if e.cause == "demonstration" and (k < last or after.size < told.size):
            out = e.apply(out)
        told = after
    for e in evidence:
        if e.cause == "scene" and out.has_positive:
            with suppress(ContradictionError):  # a table that broke the promise: the learner went on without it
                out = e.apply(out)
    return out


def _applied(space: VersionSpace, e: Evidence) -> VersionSpace:
    try:
        return e.apply(space)
    except ContradictionError:  # evidence the learner kept past a contradiction (a broken promise, ε > 0)
        return space


def ruling_out(space: VersionSpace, truth: Criteria, scene: Sequence[SceneObject]) -> np.ndarray:
    """(queries × hypotheses): whether each query's truthful answer rules each hypothesis out.

    The queries are a label query per distinct match pattern of the scene objects (objects that
    agree with the anchor on the same attributes are one query), then a feature query per attribute.
    """
    masks = space.masks
    if masks is None or space.anchor is None:
        raise AltlError("ruling_out() needs a positive example")
    k = space.index(truth)
    if k is None:
        raise AltlError("the true criteria are not among the hypotheses")
    t = int(masks[k])
    full = np.uint32((1 << space.m) - 1)
    rows = []
    if scene:
        for match in np.unique(space.match(scene)).tolist():
            miss = ~np.uint32(match) & full
            truth_yes = t & int(miss) == 0
            rows.append(((masks & miss) == 0) != truth_yes)
    for a in range(space.m):
        bit = np.uint32(1 << a)
        rows.append(((masks & bit) != 0) != bool(t & int(bit)))
    return np.array(rows, dtype=bool).reshape(len(rows), masks.size)


def fewest_answers(space: VersionSpace, truth: Criteria, scene: Sequence[SceneObject]) -> int | None:
    """The fewest truthful label/feature answers that leave only ``truth`` in ``space``.

    ``None`` when ``space`` has no positive example yet or excludes ``truth``; 0 when it is the only
    hypothesis left.
    """
    if space.masks is None or space.index(truth) is None:
        return None
    if space.size == 1:
        return 0
    cuts = ruling_out(space, truth, scene)
    wrong = cuts.any(axis=0)  # every hypothesis but the truth differs from it on some attribute
    packed = np.packbits(cuts[:, wrong].T, axis=1, bitorder="little")
    return _hitting_set_size(_minimal(_row_sets(packed)), n_queries=cuts.shape[0])


def _row_sets(packed: np.ndarray) -> set[int]:
    """The distinct rows of ``packed`` (bits packed little-endian, a row per hypothesis) as bitsets."""
    width = packed.shape[1]
    if width <= 8:  # up to 64 queries: each row is one little-endian 64-bit integer
        wide = np.zeros((packed.shape[0], 8), dtype=np.uint8)
        wide[:, :width] = packed
        return set(wide.view("<u8").ravel().tolist())
    data = packed.tobytes()
    return {int.from_bytes(data[i:i + width], "little") for i in range(0, len(data), width)}


def _minimal(groups: set[int]) -> list[int]:
    """The bitsets that contain no other one (hitting them hits every superset too)."""
    kept: list[int] = []
    for g in sorted(groups, key=lambda x: (x.bit_count(), x)):
        if not any(k & g == k for k in kept):
            kept.append(g)
    return kept


def _disjoint_count(groups: list[int]) -> int:
    """A lower bound: how many groups, taken smallest first, share no query (each needs its own)."""
    used, n = 0, 0
    for g in sorted(groups, key=int.bit_count):
        if g & used == 0:
            used |= g
            n += 1
    return n


def _greedy(groups: list[int]) -> int:
    """An upper bound: repeatedly take the query that hits the most groups left."""
    left, n = list(groups), 0
    while left:
        q = max({b for g in left for b in _bits(g)}, key=lambda b: sum(g >> b & 1 for g in left))
        left = [g for g in left if not g >> q & 1]
        n += 1
    return n


def _bits(x: int) -> list[int]:
    return [b for b in range(x.bit_length()) if x >> b & 1]


def _hitting_set_size(groups: list[int], n_queries: int) -> int:
    """The size of the smallest set of queries that hits every group (branch and bound)."""
    best = min(_greedy(groups), n_queries)

    def search(left: list[int], chosen: int) -> None:
        nonlocal best
        if not left:
            best = min(best, chosen)
            return
        if chosen + _disjoint_count(left) >= best:
            return
        pivot = min(left, key=int.bit_count)  # some query of the tightest group must be chosen
        excluded = 0
        for q in _bits(pivot):
            rest = [g & ~excluded for g in left if not g >> q & 1]
            if all(rest):  # a group whose every query was excluded cannot be hit in this branch
                search(rest, chosen + 1)
            excluded |= 1 << q  # later branches skip q: every solution with it was searched

    search(groups, 0)
    return best


def demonstrated_spaces(learner: Learner) -> list[VersionSpace]:
    """``demonstrated_space`` of every action of ``learner``."""
    # Kept with each space, named by its evidence: a finished session asks twice (bits and answers).
    return [v.memo(("demonstrated", ev), partial(demonstrated_space, v, ev))
            for v, ev in zip(learner.spaces, learner.evidence, strict=True)]


def demonstrated_bits(learner: Learner) -> float:
    """Σ log2 |V_i| over the hypotheses the demonstrations known to the criteria answers (and the
    usable-scene promise) leave: what those answers had to tell, in bits, under the uniform prior."""
    return float(sum(np.log2(v.size) for v in demonstrated_spaces(learner)))


def min_answers(learner: Learner, truths: Sequence[Criteria], scene: Sequence[SceneObject]) -> int | None:
    """Σ over actions of ``fewest_answers`` with the session's demonstrations, scene and true criteria;
    ``None`` when some action has no demonstration or its demonstrations exclude its truth."""
    total = 0
    for space, truth in zip(demonstrated_spaces(learner), truths, strict=True):
        n = fewest_answers(space, truth, scene)
        if n is None:
            return None
        total += n
    return total
