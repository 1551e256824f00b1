"""The criteria version space of one action, as bitmasks, with its posterior weights.

A criteria hypothesis gives each attribute "any" or one value. Once a positive example ``e`` is
seen, every consistent hypothesis constrains a subset of the attributes *to e's values*, so a
hypothesis is a bitmask over the attributes (bit ``a`` set: attribute ``a`` must equal ``e[a]``).
An object ``o`` is accepted by mask ``h`` iff ``h & ~match(o) == 0``, where ``match(o)`` has bit
``a`` set when ``o[a] == e[a]``. Votes, eliminations and counts are then bit operations on a numpy
array. Before the first positive example only the size of the full space is needed.

Beside the masks the space may carry log-weights: the posterior of each mask. The masks are the
hard evidence (demonstrations and executed objects keep only the masks that accept them). Label
and feature answers delete the masks they contradict when the assumed teacher error ``ε`` is 0,
the paper's learner; with ``ε > 0`` they only re-weigh them (``mask_sums.soft_update``), so no
answer can contradict. While the posterior is uniform (no log-weights: the uniform prior and
``ε = 0``, or no soft answer yet) votes are exact integer counts, as the paper's committee.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass, field, replace
from functools import partial
from typing import Any, TypeVar

import numpy as np

from altl.core.domain import Criteria, SceneObject
from altl.core.limits import MAX_ATTRIBUTES
from altl.errors import AltlError, ContradictionError
from altl.learning.mask_sums import disjoint_sums, feature_sums, match_patterns, normalise, soft_update, subset_sums
from altl.learning.priors import CriteriaPrior

T = TypeVar("T")

ZETA_MAX_ATTRIBUTES = 20  # the subset-sum table has 2^m entries (4 MiB at 20 attributes)


@dataclass(frozen=True, eq=False)
class VersionSpace:
    """The hypotheses of one action that are consistent with the hard evidence, and their weights.

    Attributes:
        cardinalities: number of values of each attribute, in domain order.
        allow_empty: whether the all-"any" hypothesis is admitted.
        anchor: value codes of the first positive example, or ``None`` before it.
        masks: the consistent hypotheses as bitmasks (sorted, ``uint32``), or ``None`` before the
            first positive example.
        log_weights: unnormalised natural-log posterior weight of each mask (``float64``, aligned
            with ``masks``), or ``None`` while every mask is equally probable.
        teacher_error: ``ε``, the probability the learner assumes that the teacher answers a label
            or feature query wrongly; 0 trusts every answer (the paper's learner).
        prior: the prior over hypotheses, which sets the first log-weights.
    """

    cardinalities: tuple[int, ...]
    allow_empty: bool = False
    anchor: tuple[int, ...] | None = None
    masks: np.ndarray | None = None
    log_weights: np.ndarray | None = None
    teacher_error: float = 0.0
    prior: CriteriaPrior = field(default_factory=CriteriaPrior)
    # Derived arrays, computed once per (immutable) space: subset sums, feature sums, weights.
    _cache: dict[Any, Any] = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self) -> None:
        if len(self.cardinalities) > MAX_ATTRIBUTES:
            raise AltlError(f"at most {MAX_ATTRIBUTES} attributes are supported")
        if not 0.0 <= self.teacher_error < 0.5:
            raise AltlError(f"the teacher error must be in [0, 0.5), got {self.teacher_error!r}")
        if self.masks is not None:
            self.masks.setflags(write=False)
        if self.log_weights is not None:
            if self.masks is None or self.log_weights.shape != self.masks.shape:
                raise AltlError("log-weights must come with masks, one each")
            self.log_weights.setflags(write=False)

    # -- sizes -----------------------------------------------------------------------------------
    @property
    def m(self) -> int:
        return len(self.cardinalities)

    @property
    def size(self) -> int:
        """|V_i|: how many hypotheses the hard evidence leaves (whatever their weights)."""
        if self.masks is None:
            n = int(np.prod([k + 1 for k in self.cardinalities], dtype=np.int64))
            return n if self.allow_empty else n - 1
        return int(self.masks.size)

    @property
    def has_positive(self) -> bool:
        return self.anchor is not None

    @property
    def is_uniform(self) -> bool:
        """Whether every hypothesis left is equally probable (votes are then exact counts)."""
        return self.log_weights is None if self.masks is not None else self.prior.is_uniform

    def _full_mask(self) -> int:
        return (1 << self.m) - 1

    def weights(self) -> np.ndarray:
        """The posterior probability of each mask (sums to 1); needs a positive example."""
        masks, lw = self._need_positive("weights"), self.log_weights
        return self.memo("weights", lambda: np.full(masks.size, 1.0 / masks.size) if lw is None else normalise(lw))

    # -- votes -----------------------------------------------------------------------------------
    def memo(self, key: Hashable, compute: Callable[[], T]) -> T:
        """``compute()``, once per space and ``key`` (which names all else the value depends on): the
        space never changes, so what is derived from it is kept with it. Arrays are made read-only."""
        if ("memo", key) not in self._cache:
            value = compute()
            if isinstance(value, np.ndarray):
                value.setflags(write=False)
            self._cache["memo", key] = value
        return self._cache["memo", key]

    def match(self, objects: Sequence[SceneObject]) -> np.ndarray:
        """``match(o)`` for each object: bit ``a`` set where ``o[a]`` equals the anchor's value (read-only)."""
        if self.anchor is None:
            raise AltlError("match() needs a positive example")
        codes = [o.codes for o in objects]  # the same scene is matched every iteration: kept
        return self.memo(("match", *codes), partial(match_patterns, codes, self.anchor))

    def positive_votes(self, objects: Sequence[SceneObject]) -> np.ndarray:
        """v+(o): how many hypotheses say each object meets the criteria (Eq. 1's v(l+))."""
        if not objects:
            return np.zeros(0, dtype=np.int64)
        if self.masks is None:
            # Each attribute either "any" or o's own value: 2^m hypotheses, less the all-"any" one.
            accepting = 2**self.m - (0 if self.allow_empty else 1)
            return np.full(len(objects), accepting, dtype=np.int64)
        return self._sums(self.match(objects), weighted=False)

    def vote_probabilities(self, objects: Sequence[SceneObject]) -> np.ndarray:
        """p(o) = Σ_{h accepts o} w_h / Σ w_h: the posterior probability that ``o`` meets the criteria.

        While the posterior is uniform this is exactly ``v+(o)/|V_i|``, the paper's
        ``pos_vote_prob``, computed from integer counts.
        """
        if self.is_uniform:
            return self.positive_votes(objects) / self.size
        if not objects:
            return np.zeros(0, dtype=np.float64)
        if self.masks is None:
            share = self.prior.full_vote_share(self.cardinalities, self.allow_empty)
            return np.full(len(objects), share, dtype=np.float64)
        return self._sums(self.match(objects), weighted=True)

    def votes(self, objects: Sequence[SceneObject]) -> tuple[np.ndarray, np.ndarray]:
        """``(v+(o), p(o))`` for each object, matching the objects against the anchor once."""
        if self.masks is None or not objects:
            return self.positive_votes(objects), self.vote_probabilities(objects)
        match = self.match(objects)
        counts = self._sums(match, weighted=False)
        return counts, counts / self.size if self.is_uniform else self._sums(match, weighted=True)

    def _sums(self, match: np.ndarray, weighted: bool) -> np.ndarray:
        """Total count (or posterior weight) of the masks accepting each match pattern."""
        masks = self._need_positive("votes")
        weights = self.weights() if weighted else None
        if self.m <= ZETA_MAX_ATTRIBUTES and masks.size * match.size > self.m << self.m:
            # Many hypotheses: sum, for every attribute pattern at once, the hypotheses inside it
            # (a subset-sum transform, m·2^m adds), then look each object's pattern up.
            table = self.memo(("subset", weighted), partial(subset_sums, masks, self.m, weights))
            return table[match].astype(np.float64 if weighted else np.int64)
        # The pairing and the candidates ask for the same votes: kept.
        sums = partial(disjoint_sums, masks, ~match & np.uint32(self._full_mask()), weights)
        return self.memo(("votes", weighted, match.tobytes()), sums).copy()

    def feature_counts(self) -> np.ndarray:
        """j(f) for each attribute: how many hypotheses constrain it (Eq. 3)."""
        if self.masks is None:
            total = np.prod([k + 1 for k in self.cardinalities], dtype=np.int64)
            return np.array([total // (k + 1) * k for k in self.cardinalities], dtype=np.int64)
        return self.memo("features", partial(feature_sums, self.masks, self.m)).copy()

    def feature_shares(self) -> np.ndarray:
        """j(f) = Σ_{h constrains f} w_h / Σ w_h for each attribute (exactly j(f)/|V_i| while uniform)."""
        if self.is_uniform:
            return self.feature_counts() / self.size
        if self.masks is None:
            return self.prior.full_feature_shares(self.cardinalities, self.allow_empty)
        return self.memo("feature_shares", partial(feature_sums, self.masks, self.m, self.weights())).copy()

    def accepts(self, obj: SceneObject) -> np.ndarray:
        """For each hypothesis, whether it accepts ``obj``."""
        masks = self._need_positive("accepts()")
        miss = ~self.match([obj])[0] & np.uint32(self._full_mask())
        return (masks & miss) == 0

    def constrains(self, attribute: int) -> np.ndarray:
        """For each hypothesis, whether it constrains ``attribute``."""
        masks = self._need_positive("constrains()")
        return (masks >> np.uint32(attribute)) & np.uint32(1) == 1

    # -- updates (each returns a new space) ------------------------------------------------------
    def with_positive(self, obj: SceneObject) -> VersionSpace:
        """Hard evidence: keep the hypotheses accepting ``obj``; the first one creates the masks, prior-weighted."""
        if self.masks is None:
            start = 0 if self.allow_empty else 1
            masks = np.arange(start, 1 << self.m, dtype=np.uint32)
            weights = self.prior.log_weights(masks, self.m)
            return replace(self, anchor=tuple(obj.codes), masks=masks, log_weights=weights, _cache={})
        why = f"no hypothesis left accepts object {_name(obj)}"
        return self.memo(("positive", obj.codes), lambda: self._keep(self.accepts(obj), why))  # executions repeat

    def with_demonstration(self, obj: SceneObject) -> VersionSpace:
        """A demonstration: ``with_positive``, then (a later one) its likelihood (no log-weights yet: zeros)."""
        kept = self.with_positive(obj)
        factor = None if self.masks is None else self.prior.demonstration_log_factor(kept.masks, self.cardinalities)
        if factor is None:
            return kept
        return replace(kept, log_weights=factor + (0.0 if kept.log_weights is None else kept.log_weights), _cache={})

    def with_negative(self, obj: SceneObject) -> VersionSpace:
        """Hard evidence: keep the hypotheses that reject ``obj``."""
        self._need_positive("a negative example")
        return self._keep(~self.accepts(obj), f"no hypothesis left rejects object {_name(obj)}")

    def with_scene(self, objects: Sequence[SceneObject]) -> VersionSpace:
        """Hard evidence: keep the hypotheses that accept at least one of ``objects`` (a usable scene)."""
        masks = self._need_positive("a usable scene")
        misses = np.unique(~self.match(objects) & np.uint32(self._full_mask()))  # one per match pattern
        usable = ((masks[:, None] & misses[None, :]) == 0).any(axis=1)
        return self._keep(usable, "no hypothesis left accepts any object on the table")

    def with_label(self, obj: SceneObject, meets: bool) -> VersionSpace:
        """A label answer ("can I use ``obj``?"): delete (ε = 0) or re-weigh (ε > 0) what disagrees."""
        self._need_positive("a label answer")
        if self.teacher_error == 0:
            return self.with_positive(obj) if meets else self.with_negative(obj)
        return self._weigh(self.accepts(obj) == meets)

    def with_feature(self, attribute: int, relevant: bool) -> VersionSpace:
        """Feature answer: keep (ε = 0) or favour (ε > 0) the hypotheses that agree on ``attribute``."""
        self._need_positive("a feature answer")
        agrees = self.constrains(attribute) == relevant
        if self.teacher_error > 0:
            return self._weigh(agrees)
        word = "constrains" if relevant else "ignores"
        return self._keep(agrees, f"no hypothesis left {word} attribute {attribute}")

    def restarted(self) -> VersionSpace:
        """The same kind of space (attributes, prior, ε) before any evidence."""
        return VersionSpace(self.cardinalities, self.allow_empty, teacher_error=self.teacher_error, prior=self.prior)

    def _keep(self, keep: np.ndarray, why: str) -> VersionSpace:
        if not keep.any():
            raise ContradictionError(why, action=-1)
        masks = self._need_positive("an update")
        if keep.all():  # nothing ruled out (e.g. an execution the learner was sure of): the same space
            return self
        weights = None if self.log_weights is None else self.log_weights[keep]
        return replace(self, masks=masks[keep], log_weights=weights, _cache={})

    def _weigh(self, agrees: np.ndarray) -> VersionSpace:
        masks = self._need_positive("an update")
        base = np.zeros(masks.size) if self.log_weights is None else self.log_weights
        return replace(self, log_weights=soft_update(base, agrees, self.teacher_error), _cache={})

    def _need_positive(self, what: str) -> np.ndarray:
        if self.masks is None:
            raise AltlError(f"{what} needs a positive example first (a demonstration)")
        return self.masks

    # -- reading ---------------------------------------------------------------------------------
    def hypotheses(self, limit: int | None = None) -> list[Criteria]:
        """The remaining hypotheses as criteria, in mask order (``limit`` caps how many)."""
        if self.masks is None:
            return []
        return [self.criteria_of(int(h)) for h in (self.masks[:limit] if limit is not None else self.masks)]

    def criteria_of(self, mask: int) -> Criteria:
        """The criteria a mask stands for: the anchor's value of each attribute it constrains."""
        if self.anchor is None:
            raise AltlError("criteria_of() needs a positive example")
        return Criteria(tuple((a, self.anchor[a]) for a in range(self.m) if mask >> a & 1))

    def contains(self, criteria: Criteria) -> bool:
        """Whether ``criteria`` is still a member of the space."""
        if self.masks is None:
            return bool(criteria.terms) or self.allow_empty
        return self.index(criteria) is not None

    def index(self, criteria: Criteria) -> int | None:
        """Where ``criteria`` sits in ``masks`` (and ``weights()``), or ``None`` when it is not there."""
        if self.masks is None or self.anchor is None:
            return None
        mask = 0
        for a, v in criteria.terms:
            if self.anchor[a] != v:
                return None
            mask |= 1 << a
        k = int(np.searchsorted(self.masks, mask))
        return k if k < self.masks.size and int(self.masks[k]) == mask else None


def _name(obj: SceneObject) -> str:
    return str(obj.id) if obj.id is not None else "(unnamed)"
