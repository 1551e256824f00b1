"""The expectations model h_i^E: a bivariate Gaussian over settled (x, z) locations, and Eq. 2.

Two demonstrations give a singular sample covariance (the stack puts every tile of an action at the
same height), so the model's covariance is the maximum-likelihood sample covariance plus a stated
prior: ``Σ = S + diag(prior_std²)``. The prior is recorded in every session.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from altl.errors import AltlError

_GRID = 241  # radii tried before the local refinement of the Eq. 2 maximum


@dataclass(frozen=True, eq=False)
class LocationModel:
    """Settled points ``D_i`` (n × 2, cm) and the prior floor (σ_x, σ_z) in cm."""

    points: np.ndarray
    prior_std: tuple[float, float]

    @classmethod
    def empty(cls, prior_std: tuple[float, float]) -> LocationModel:
        return cls(np.zeros((0, 2)), tuple(float(s) for s in prior_std))

    def __post_init__(self) -> None:
        self.points.setflags(write=False)

    @property
    def n(self) -> int:
        return int(self.points.shape[0])

    def with_point(self, point: tuple[float, float]) -> LocationModel:
        """The model after a "yes" (or a demonstration) at ``point``."""
        pts = np.vstack([self.points, np.asarray(point, dtype=float).reshape(1, 2)])
        return LocationModel(pts, self.prior_std)

    @property
    def mean(self) -> np.ndarray:
        if self.n == 0:
            raise AltlError("the location model has no points yet")
        return self.points.mean(axis=0)

    @property
    def prior(self) -> np.ndarray:
        return np.diag(np.square(self.prior_std))

    @property
    def cov(self) -> np.ndarray:
        """Σ_D: maximum-likelihood sample covariance plus the prior floor."""
        if self.n == 0:
            return self.prior
        d = self.points - self.mean
        return d.T @ d / self.n + self.prior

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
        """Eq. 2: ``U(q) = P(q|D)(|Σ_{D∪{q}}| − |Σ_D|)`` for each row of ``points``."""
        q = np.atleast_2d(points)
        n, m = self.n, self.mean
        s = self.cov - self.prior
        diff = q - m
        # Σ_{D∪{q}} = (n S + n/(n+1) (q−m)(q−m)ᵀ)/(n+1) + prior, vectorised over q.
        outer = diff[:, :, None] * diff[:, None, :]
        new = (n * s + (n / (n + 1)) * outer) / (n + 1) + self.prior
        det_new = new[:, 0, 0] * new[:, 1, 1] - new[:, 0, 1] * new[:, 1, 0]
        return self.density(q) * (det_new - np.linalg.det(self.cov))

    def query_point(self, rng: np.random.Generator, theta_dist: float) -> tuple[np.ndarray, float]:
        """The Eq. 2 query point within Mahalanobis radius ``theta_dist``, and its deviation.

        U depends on q almost only through its Mahalanobis radius, so its maximisers form a ring.
        The direction rule: an angle drawn uniformly from ``rng`` in the whitened plane; along that
        ray the radius maximising U is found on a grid, refined on a finer grid between the best
        point's neighbours, and finished with the vertex of the parabola through the best three.
        """
        angle = rng.uniform(0.0, 2 * np.pi)
        chol = np.linalg.cholesky(self.cov)
        direction = chol @ np.array([np.cos(angle), np.sin(angle)])
        mean = self.mean

        def along(r: np.ndarray) -> np.ndarray:
            return mean + np.outer(r, direction)

        r = _argmax_along(lambda rs: self.utility(along(rs)), 0.0, theta_dist)
        point = along(np.array([r]))[0]
        return point, r / theta_dist


def _argmax_along(f, lo: float, hi: float) -> float:
    """The argmax of a smooth ``f`` on [lo, hi]: a coarse grid, a fine grid, a parabola vertex.

    Vectorised grids instead of a scalar optimiser: two numpy calls, and no scipy.optimize import.
    """
    radii = np.linspace(lo, hi, _GRID)
    for _ in range(2):
        u = f(radii)
        k = int(np.argmax(u))
        if k == 0 or k == radii.size - 1:
            return float(radii[k])
        fine = np.linspace(radii[k - 1], radii[k + 1], 201)
        radii = fine
    u = f(radii)
    k = int(np.argmax(u))
    r = float(radii[k])
    if 0 < k < radii.size - 1:
        u0, u1, u2 = u[k - 1], u[k], u[k + 1]
        curvature = u0 - 2 * u1 + u2
        if curvature < 0:
            candidate = r + 0.5 * (radii[1] - radii[0]) * (u0 - u2) / curvature
            if f(np.array([candidate]))[0] >= u1:
                r = float(candidate)
    return r
