"""Prior probabilities of criteria hypotheses: the paper's uniform prior and a sparse one.

A hypothesis constrains ``k`` of the ``m`` attributes. The ``uniform`` prior (the paper's) gives
every hypothesis the same probability. The ``sparse`` prior gives a hypothesis with ``k``
constraints a probability proportional to ``ρ^k (1 − ρ)^(m − k)``, whatever values it names, as
if each attribute were constrained independently with probability ``ρ``. Its one parameter is the
number of attributes a criterion is expected to constrain, ``μ``: ``ρ = min(1/2, μ/m)``, so that
the prior means the same at 3 attributes as at 16. At ``ρ = 1/2`` its prior weights are the uniform
prior's, which already expects ``m/2 ≤ μ`` constraints: a prior cannot be sparser than that by
favouring more. Its demonstration likelihood (below) still applies there.

A hypothesis that rejects a demonstration has probability 0. After the first positive example a
mask's weight is the same formula over the masks that are left. The sparse prior is also a model of
how demonstrations arise (the criteria's values, the other attributes uniform), so each later
demonstration multiplies a mask's weight by ``k_a`` for every attribute ``a`` it constrains: two
demonstrations that agree on an attribute by chance are less likely than by necessity
(``demonstration_log_factor``), at every ``ρ`` (altl before the ``sparse_at_half`` option dropped it
at ``ρ = 1/2``, where the sparse prior was then the uniform one). Under the uniform prior
demonstrations only restrict, as in the paper.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from altl.errors import AltlError

PRIOR_KINDS = ("uniform", "sparse")


@dataclass(frozen=True)
class CriteriaPrior:
    """The prior over one action's criteria hypotheses.

    Attributes:
        attribute_probability: ``ρ``, the prior probability that a criterion constrains any one
            attribute; ``1/2`` is the paper's uniform prior, smaller values favour hypotheses that
            constrain fewer attributes.
        demonstration_likelihood: whether a demonstration after the first multiplies a mask's
            weight by its likelihood (the sparse prior); false for the uniform prior (the paper's).
    """

    attribute_probability: float = 0.5
    demonstration_likelihood: bool = False

    def __post_init__(self) -> None:
        if not 0.0 < self.attribute_probability <= 0.5:
            raise AltlError(f"a criteria prior needs 0 < ρ ≤ 1/2, got {self.attribute_probability!r}")

    @classmethod
    def named(cls, kind: str, mean_attributes: float, m: int, likelihood_at_half: bool = True) -> CriteriaPrior:
        """The prior called ``kind`` for ``m`` attributes.

        Args:
            kind: ``uniform`` or ``sparse``.
            mean_attributes: ``μ``, how many attributes the sparse prior expects a criterion to
                constrain (ignored by the uniform prior).
            m: the number of attributes of the domain.
            likelihood_at_half: whether the sparse prior weighs demonstrations by their likelihood
                also when ``ρ`` is capped at 1/2 (false: altl before the ``sparse_at_half`` option,
                whose sparse prior was then exactly the uniform one).
        """
        if kind == "uniform" or m == 0:
            return cls()
        if kind == "sparse":
            if mean_attributes <= 0:
                raise AltlError(f"the sparse prior needs a positive mean, got {mean_attributes!r}")
            rho = min(0.5, mean_attributes / m)
            return cls(rho, demonstration_likelihood=rho < 0.5 or likelihood_at_half)
        raise AltlError(f"unknown criteria prior {kind!r} (known: {', '.join(PRIOR_KINDS)})")

    @property
    def is_uniform(self) -> bool:
        """Whether every hypothesis is equally likely (the paper's prior)."""
        return self.attribute_probability == 0.5

    @property
    def log_odds(self) -> float:
        """``log(ρ / (1 − ρ))``: how much each further constraint changes a log prior (≤ 0)."""
        rho = self.attribute_probability
        return math.log(rho) - math.log1p(-rho)

    def log_weights(self, masks: np.ndarray, m: int) -> np.ndarray | None:
        """Unnormalised log prior of each mask (``k·log_odds``), or ``None`` when uniform."""
        if self.is_uniform:
            return None
        return popcount(masks, m).astype(np.float64) * self.log_odds

    def demonstration_log_factor(self, masks: np.ndarray | None, cardinalities: Sequence[int]) -> np.ndarray | None:
        """What a demonstration after the first adds to each mask's log-weight, or ``None`` (the
        uniform prior: demonstrations only restrict).

        The sparse prior models how demonstrations arise: an object that meets the criteria, each
        attribute they leave free taking any of its ``k_a`` values with probability ``1/k_a``. So a
        later demonstration multiplies a mask's weight by ``k_a`` for every attribute it constrains
        (the demonstrations agree there by necessity, elsewhere by chance). The first one only creates
        the masks: its likelihood ``Π_{a free} 1/k_a``, over the prior ``ρ/k_a`` of each constraint's
        value, leaves ``ρ^k (1 − ρ)^(m − k)``. This holds at every ``ρ``, 1/2 included.
        """
        if not self.demonstration_likelihood or masks is None:
            return None
        logs = np.log(np.asarray(cardinalities, dtype=np.float64))
        bits = (masks[:, None] >> np.arange(len(cardinalities), dtype=np.uint32)) & np.uint32(1)
        return bits @ logs

    # -- the full space, before the first positive example ---------------------------------------
    # Each attribute independently: "any" (weight 1 − ρ) or one of its k_a values (ρ each), less
    # the all-"any" hypothesis when it is not admitted.
    def _full_total(self, cardinalities: Sequence[int], allow_empty: bool) -> float:
        rho = self.attribute_probability
        total = math.prod((1 - rho) + k * rho for k in cardinalities)
        return total if allow_empty else total - (1 - rho) ** len(cardinalities)

    def full_vote_share(self, cardinalities: Sequence[int], allow_empty: bool) -> float:
        """Prior probability that a criterion accepts any one object (the same for every object):
        each attribute "any" or the object's own value."""
        rho = self.attribute_probability
        accepting = 1.0 if allow_empty else 1.0 - (1 - rho) ** len(cardinalities)
        return accepting / self._full_total(cardinalities, allow_empty)

    def full_feature_shares(self, cardinalities: Sequence[int], allow_empty: bool) -> np.ndarray:
        """Prior probability that a criterion constrains each attribute."""
        rho = self.attribute_probability
        per = [(1 - rho) + k * rho for k in cardinalities]
        weight = [k * rho * math.prod(per[:a] + per[a + 1 :]) for a, k in enumerate(cardinalities)]
        return np.array(weight, dtype=np.float64) / self._full_total(cardinalities, allow_empty)

    def full_map_probability(self, cardinalities: Sequence[int], allow_empty: bool) -> float:
        """Prior probability of the single most probable hypothesis (fewest constraints, as ρ ≤ 1/2)."""
        rho, m = self.attribute_probability, len(cardinalities)
        best = (1 - rho) ** m if allow_empty else rho * (1 - rho) ** (m - 1)
        return best / self._full_total(cardinalities, allow_empty)


def popcount(masks: np.ndarray, m: int) -> np.ndarray:
    """How many attributes each mask constrains (its number of set bits among the low ``m``)."""
    counts = np.zeros(masks.shape, dtype=np.int64)
    for a in range(m):
        counts += (masks >> np.uint32(a)) & np.uint32(1)
    return counts
