"""The criteria version space of one action, as bitmasks (design §3).

A criteria hypothesis gives each attribute "any" or one value. Once a positive example ``e`` is
seen, every consistent hypothesis constrains a subset of the attributes *to e's values*, so a
hypothesis is a bitmask over the attributes (bit ``a`` set: attribute ``a`` must equal ``e[a]``).
An object ``o`` is accepted by mask ``h`` iff ``h & ~match(o) == 0``, where ``match(o)`` has bit
``a`` set when ``o[a] == e[a]``. Votes, eliminations and counts are then bit operations on a numpy
array. Before the first positive example only the size of the full space is needed.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from altl.core.domain import Criteria, SceneObject
from altl.errors import AltlError, ContradictionError

MAX_ATTRIBUTES = 24  # 2**24 masks is 64 MiB as uint32: far beyond any task we know of
ZETA_MAX_ATTRIBUTES = 20  # the subset-count table has 2^m entries (4 MiB at 20 attributes)


@dataclass(frozen=True, eq=False)
class VersionSpace:
    """The hypotheses of one action that are consistent with everything seen so far.

    Attributes:
        cardinalities: number of values of each attribute, in domain order.
        allow_empty: whether the all-"any" hypothesis is admitted.
        anchor: value codes of the first positive example, or ``None`` before it.
        masks: the consistent hypotheses as bitmasks (sorted, ``uint32``), or ``None`` before the
            first positive example.
    """

    cardinalities: tuple[int, ...]
    allow_empty: bool = False
    anchor: tuple[int, ...] | None = None
    masks: np.ndarray | None = None
    # Derived arrays, computed once per (immutable) space: subset counts, feature counts.
    _cache: dict = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self) -> None:
        if len(self.cardinalities) > MAX_ATTRIBUTES:
            raise AltlError(f"at most {MAX_ATTRIBUTES} attributes are supported")
        if self.masks is not None:
            self.masks.setflags(write=False)

    # -- sizes -----------------------------------------------------------------------------------
    @property
    def m(self) -> int:
        return len(self.cardinalities)

    @property
    def size(self) -> int:
        if self.masks is None:
            n = int(np.prod([k + 1 for k in self.cardinalities], dtype=np.int64))
            return n if self.allow_empty else n - 1
        return int(self.masks.size)

    @property
    def has_positive(self) -> bool:
        return self.anchor is not None

    def _full_mask(self) -> int:
        return (1 << self.m) - 1

    # -- votes -----------------------------------------------------------------------------------
    def match(self, objects: Sequence[SceneObject]) -> np.ndarray:
        """``match(o)`` for each object: bit ``a`` set where ``o[a]`` equals the anchor's value."""
        if self.anchor is None:
            raise AltlError("match() needs a positive example")
        codes = np.array([o.codes for o in objects], dtype=np.int64).reshape(len(objects), self.m)
        eq = codes == np.array(self.anchor, dtype=np.int64)
        weights = (1 << np.arange(self.m, dtype=np.uint32)).astype(np.uint32)
        return (eq.astype(np.uint32) * weights).sum(axis=1, dtype=np.uint32)

    def positive_votes(self, objects: Sequence[SceneObject]) -> np.ndarray:
        """v+(o): how many hypotheses say each object meets the criteria (Eq. 1's v(l+))."""
        if not objects:
            return np.zeros(0, dtype=np.int64)
        if self.masks is None:
            # Each attribute either "any" or o's own value: 2^m hypotheses, less the all-"any" one.
            accepting = 2**self.m - (0 if self.allow_empty else 1)
            return np.full(len(objects), accepting, dtype=np.int64)
        match = self.match(objects)
        if self.m <= ZETA_MAX_ATTRIBUTES and self.masks.size * len(objects) > self.m << self.m:
            # Many hypotheses: count, for every attribute pattern at once, the hypotheses inside
            # it (a subset-sum transform, m·2^m adds), then look each object's pattern up.
            return self._subset_counts()[match].astype(np.int64)
        key = ("votes", match.tobytes())
        if key not in self._cache:  # the pairing and the candidates ask for the same votes
            self._cache[key] = _count_disjoint(self.masks, ~match & np.uint32(self._full_mask()))
        return self._cache[key].copy()

    def _subset_counts(self) -> np.ndarray:
        """``c[s]`` = how many hypotheses are subsets of the attribute pattern ``s`` (cached)."""
        if "subset" not in self._cache:
            c = np.zeros(1 << self.m, dtype=np.int32)
            c[self.masks] = 1
            for bit in range(self.m):
                view = c.reshape(-1, 2, 1 << bit)
                view[:, 1, :] += view[:, 0, :]
            c.setflags(write=False)
            self._cache["subset"] = c
        return self._cache["subset"]

    def feature_counts(self) -> np.ndarray:
        """j(f) for each attribute: how many hypotheses constrain it (Eq. 3)."""
        if self.masks is None:
            total = np.prod([k + 1 for k in self.cardinalities], dtype=np.int64)
            return np.array([total // (k + 1) * k for k in self.cardinalities], dtype=np.int64)
        if "features" not in self._cache:
            counts = [np.count_nonzero(self.masks & np.uint32(1 << a)) for a in range(self.m)]
            self._cache["features"] = np.array(counts, dtype=np.int64)
        return self._cache["features"].copy()

    def accepts(self, obj: SceneObject) -> np.ndarray:
        """For each hypothesis, whether it accepts ``obj``."""
        if self.masks is None:
            raise AltlError("accepts() needs a positive example")
        miss = ~self.match([obj])[0] & np.uint32(self._full_mask())
        return (self.masks & miss) == 0

    # -- updates (each returns a new space) ------------------------------------------------------
    def with_positive(self, obj: SceneObject) -> VersionSpace:
        """Keep the hypotheses that accept ``obj`` (a demonstration, or a "yes" to a label query)."""
        if self.masks is None:
            start = 0 if self.allow_empty else 1
            masks = np.arange(start, 1 << self.m, dtype=np.uint32)
            return VersionSpace(self.cardinalities, self.allow_empty, tuple(obj.codes), masks)
        return self._keep(self.accepts(obj), f"no hypothesis left accepts object {_name(obj)}")

    def with_negative(self, obj: SceneObject) -> VersionSpace:
        """Keep the hypotheses that reject ``obj`` (a "no" to a label query)."""
        self._need_positive("a negative example")
        return self._keep(~self.accepts(obj), f"no hypothesis left rejects object {_name(obj)}")

    def with_feature(self, attribute: int, relevant: bool) -> VersionSpace:
        """Feature query answer: keep hypotheses that constrain ``attribute`` (yes) or don't (no)."""
        self._need_positive("a feature answer")
        constrains = (self.masks >> np.uint32(attribute)) & np.uint32(1) == 1
        keep = constrains if relevant else ~constrains
        word = "constrains" if relevant else "ignores"
        return self._keep(keep, f"no hypothesis left {word} attribute {attribute}")

    def _keep(self, keep: np.ndarray, why: str) -> VersionSpace:
        if not keep.any():
            raise ContradictionError(why, action=-1)
        return VersionSpace(self.cardinalities, self.allow_empty, self.anchor, self.masks[keep])

    def _need_positive(self, what: str) -> None:
        if self.masks is None:
            raise AltlError(f"{what} needs a positive example first (a demonstration)")

    # -- reading ---------------------------------------------------------------------------------
    def hypotheses(self, limit: int | None = None) -> list[Criteria]:
        """The remaining hypotheses as criteria (``limit`` caps how many are returned)."""
        if self.masks is None:
            return []
        out = []
        for h in self.masks[:limit] if limit is not None else self.masks:
            h = int(h)
            terms = tuple((a, self.anchor[a]) for a in range(self.m) if h >> a & 1)
            out.append(Criteria(terms))
        return out

    def contains(self, criteria: Criteria) -> bool:
        """Whether ``criteria`` is still a member of the space."""
        if self.masks is None:
            return bool(criteria.terms) or self.allow_empty
        mask = 0
        for a, v in criteria.terms:
            if self.anchor[a] != v:
                return False
            mask |= 1 << a
        return bool(np.any(self.masks == mask))


def _count_disjoint(masks: np.ndarray, misses: np.ndarray) -> np.ndarray:
    """For each ``miss`` in ``misses``: how many masks share no bit with it."""
    # Chunked so that a 65535 x 32 problem does not build one huge temporary.
    out = np.empty(misses.size, dtype=np.int64)
    step = max(1, 2_000_000 // max(1, masks.size))
    for start in range(0, misses.size, step):
        block = misses[start : start + step]
        out[start : start + step] = np.count_nonzero((block[:, None] & masks[None, :]) == 0, axis=1)
    return out


def _name(obj: SceneObject) -> str:
    return str(obj.id) if obj.id is not None else "(unnamed)"
