"""The expectations model h_i^E: a bivariate Gaussian over settled (x, z) locations, and Eq. 2.

Two demonstrations give a singular sample covariance (the stack puts every tile of an action at the
same height), so the model's covariance is the maximum-likelihood sample covariance plus a stated
prior: ``Σ = S + diag(prior_std²)``. The prior is recorded in every session.

A teacher may say "yes" by mistake. With ``outlier_radius`` set, each point that came from an answer
(not a demonstration) is weighted by how far it lies from the model built from all the *other*
points (leave-one-out Mahalanobis distance ``d``): weight 1 up to ``outlier_radius`` = k, ``(k/d)²``
beyond. The mean and sample covariance are then the weighted ones, and Eq. 2 counts the weights'
sum as the number of points. With no point beyond k, or with the rule off (the default), the model
is exactly the unweighted one.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from altl.errors import AltlError
from altl.learning.location_query import RULES, ExactQuery, QueryRule, ray_query

# The leave-one-out model of the others needs this many points before it may outvote one: with
# fewer, the floor dominates it and a correct "yes" at the edge of the query disk would look far.
MIN_OTHERS = 2


@dataclass(frozen=True, eq=False)
class LocationModel:
    """Settled points ``D_i`` and the prior floor of the location model.

    Attributes:
        points: n × 2 settled (x, z) points in cm, in the order they were accepted.
        prior_std: the floor (σ_x, σ_z) in cm, added as ``diag(σ²)`` to the sample covariance.
        trusted: n booleans, True for a demonstration (never down-weighted), False for a point the
            teacher accepted by answering "yes". None means every point is trusted.
        outlier_radius: k, the leave-one-out Mahalanobis distance beyond which an untrusted point is
            down-weighted by ``(k/d)²``; None (the default) turns the robust rule off.
    """

    points: np.ndarray
    prior_std: tuple[float, float]
    trusted: np.ndarray | None = None
    outlier_radius: float | None = None

    @classmethod
    def empty(cls, prior_std: tuple[float, float], outlier_radius: float | None = None) -> LocationModel:
        std = (float(prior_std[0]), float(prior_std[1]))
        return cls(np.zeros((0, 2)), std, np.zeros(0, dtype=bool), outlier_radius)

    def __post_init__(self) -> None:
        if self.trusted is None:
            object.__setattr__(self, "trusted", np.ones(self.points.shape[0], dtype=bool))
        if self.trusted_mask.shape != (self.points.shape[0],):
            raise AltlError("a location model needs one trusted flag per point")
        if self.outlier_radius is not None and not self.outlier_radius > 0:
            raise AltlError(f"the outlier radius must be positive, not {self.outlier_radius}")
        self.points.setflags(write=False)
        self.trusted_mask.setflags(write=False)

    @property
    def n(self) -> int:
        return int(self.points.shape[0])

    @property
    def trusted_mask(self) -> np.ndarray:
        """The ``trusted`` flags as an array (set in ``__post_init__``, so never None here)."""
        mask = self.trusted
        if mask is None:  # pragma: no cover - __post_init__ fills it
            raise AltlError("the location model has no trusted flags")
        return mask

    def with_point(self, point: tuple[float, float], trusted: bool = True) -> LocationModel:
        """The model after a demonstration (``trusted``) or a "yes" (not trusted) at ``point``."""
        pts = np.vstack([self.points, np.asarray(point, dtype=float).reshape(1, 2)])
        flags = np.append(self.trusted_mask, bool(trusted))
        return LocationModel(pts, self.prior_std, flags, self.outlier_radius)

    @cached_property
    def weights(self) -> np.ndarray:
        """Each point's weight in the model: all 1 unless the robust rule down-weights one."""
        w = np.ones(self.n)
        k = self.outlier_radius
        if k is None or self.n - 1 < MIN_OTHERS:
            return w
        for i in np.flatnonzero(~self.trusted_mask):
            others = np.delete(self.points, i, axis=0)
            d = others - others.mean(axis=0)
            cov = d.T @ d / others.shape[0] + self.prior
            x = self.points[i] - others.mean(axis=0)
            dist = float(np.sqrt(x @ np.linalg.solve(cov, x)))
            if dist > k:
                w[i] = (k / dist) ** 2
        return w

    @cached_property
    def weighted(self) -> bool:
        """True when the robust rule down-weights at least one point."""
        if self.outlier_radius is None:
            return False  # every weight is 1
        return bool(np.any(self.weights < 1.0))

    @cached_property
    def effective_n(self) -> float:
        """The number of points Eq. 2 counts: ``n``, or the weights' sum when some are down-weighted."""
        return float(self.weights.sum()) if self.weighted else self.n

    # The model is immutable, so its statistics are computed once (read-only arrays): the loop asks
    # for the mean of every action it executes and for a query point of the asked ones, and an
    # action whose model did not change keeps the same object across the learner's updates.
    @cached_property
    def mean(self) -> np.ndarray:
        if self.n == 0:
            raise AltlError("the location model has no points yet")
        if self.weighted:
            return _frozen(self.weights @ self.points / self.weights.sum())
        return _frozen(self.points.mean(axis=0))

    @cached_property
    def prior(self) -> np.ndarray:
        return _frozen(np.diag(np.square(self.prior_std)))

    @cached_property
    def cov(self) -> np.ndarray:
        """Σ_D: maximum-likelihood (weighted) sample covariance plus the prior floor."""
        if self.n == 0:
            return self.prior
        d = self.points - self.mean
        if self.weighted:
            return _frozen((self.weights[:, None] * d).T @ d / self.weights.sum() + self.prior)
        return _frozen(d.T @ d / self.n + self.prior)

    @cached_property
    def _exact_plan(self) -> ExactQuery:
        """Everything of the exact Eq. 2 maximiser that does not depend on the drawn angle."""
        return ExactQuery.of(self.mean, self.cov - self.prior, self.prior, self.effective_n)

    def mahalanobis(self, point: np.ndarray) -> np.ndarray:
        """dist(q, D_i) for one point or an array of points."""
        q = np.atleast_2d(point) - self.mean
        sol = np.linalg.solve(self.cov, q.T).T
        return np.sqrt(np.einsum("ij,ij->i", q, sol))

    def density(self, point: np.ndarray) -> np.ndarray:
        """P(q | D_i), the Gaussian density (1/cm²)."""
        d2 = self.mahalanobis(point) ** 2
        return np.exp(-0.5 * d2) / (2 * np.pi * np.sqrt(np.linalg.det(self.cov)))

    def utility(self, points: np.ndarray) -> np.ndarray:
        """Eq. 2: ``U(q) = P(q|D)(|Σ_{D∪{q}}| − |Σ_D|)`` for each row of ``points`` (1/cm² · cm⁴)."""
        q = np.atleast_2d(points)
        n, m = self.effective_n, self.mean
        s = self.cov - self.prior
        diff = q - m
        # Σ_{D∪{q}} = (n S + n/(n+1) (q−m)(q−m)ᵀ)/(n+1) + prior, vectorised over q.
        outer = diff[:, :, None] * diff[:, None, :]
        new = (n * s + (n / (n + 1)) * outer) / (n + 1) + self.prior
        det_new = new[:, 0, 0] * new[:, 1, 1] - new[:, 0, 1] * new[:, 1, 0]
        return self.density(q) * (det_new - np.linalg.det(self.cov))

    def query_point(
        self, rng: np.random.Generator, theta_dist: float, rule: QueryRule = "ray"
    ) -> tuple[np.ndarray, float]:
        """The Eq. 2 query point within Mahalanobis radius ``theta_dist``, and its deviation.

        Args:
            rng: the session's generator; exactly one ``uniform(0, 2π)`` is drawn, whatever the rule.
            theta_dist: θ_dist, the largest Mahalanobis radius of a query point.
            rule: ``"exact"``, the closed-form maximiser over the disk, or ``"ray"``, the best point
                along a random whitened ray (the rule earlier sessions were recorded with).

        Returns:
            The point (cm) and its deviation ``dist(q, D_i)/θ_dist`` in [0, 1].
        """
        if rule not in RULES:
            raise AltlError(f"unknown location query rule {rule!r}; expected one of {', '.join(RULES)}")
        if self.n == 0:
            raise AltlError("the location model has no points yet: no query point without a mean")
        angle = float(rng.uniform(0.0, 2 * np.pi))
        if rule == "exact":
            point, r = self._exact_plan.point(angle, theta_dist)
        else:
            point, r = ray_query(self.utility, self.mean, self.cov, angle, theta_dist)
        return point, r / theta_dist


def _frozen(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)
    return a
