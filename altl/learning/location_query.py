"""Where to ask "can it go here?": the point within Mahalanobis radius θ_dist that maximises Eq. 2.

Two rules, both pure functions of the model's statistics and one drawn angle:

- ``exact`` — the closed-form maximiser over the whole disk (derivation below);
- ``ray`` — the earlier rule: a random ray in the whitened plane and a grid search along it. It is not
  the maximiser of the disk (the utility depends on the direction), but sessions recorded with it must
  still replay bit for bit, so it stays, unchanged.

Both rules draw exactly one ``rng.uniform(0, 2π)`` per query, so every later random choice of a session
is the same whichever rule is used.

**The closed form.** Let the model hold ``n`` (effective) points with mean ``m``, maximum-likelihood
sample covariance ``S`` and prior floor ``P``; ``Σ = S + P`` and ``L = chol Σ``. Adding a point ``q`` with
``δ = q − m`` moves the mean to ``m + δ/(n+1)`` and the sample covariance to
``S' = n/(n+1)·S + n/(n+1)²·δδᵀ``, so ``Σ' = B + c·δδᵀ`` with ``B = n/(n+1)·S + P`` and
``c = n/(n+1)²``. The matrix determinant lemma gives ``|Σ'| = |B|·(1 + c·δᵀB⁻¹δ)``. Write
``δ = r·L·u`` (``r`` the Mahalanobis radius, ``u`` a unit vector of the whitened plane); then
``δᵀB⁻¹δ = r²·λ(u)`` with ``λ(u) = uᵀ M u`` and ``M = Lᵀ B⁻¹ L``, and the density is
``exp(−r²/2)/(2π√|Σ|)``, so

    U(r, u) = exp(−r²/2) · (a + b(u)·r²) / (2π√|Σ|),   a = |B| − |Σ|,  b(u) = c·|B|·λ(u).

For every ``r > 0``, ``U`` grows with ``λ(u)``: the best direction is the top eigenvector ``v`` of ``M``
whatever the radius, so the maximum over the disk lies on the line ``m ± r·L·v``. Along it, with
``t = r²``, ``d/dt [e^{−t/2}(a + b t)] = e^{−t/2}(b − (a + b t)/2)``, positive below
``t* = 2 − a/b`` and negative above: ``U`` is unimodal in ``t`` and the radius is
``r = min(θ_dist, √max(t*, 0))``. Since ``B ⪯ Σ``, ``a ≤ 0`` and ``t* ≥ 2`` for this estimator; when
``θ_dist² < −a/b`` the utility is negative on the whole disk and its maximum is still at ``r = θ_dist``
(it rises all the way to the boundary). ``U`` is even in ``δ``: ``+v`` and ``−v`` are equally good, and the
drawn angle chooses (``+v`` when it is below π), ``v`` signed so that its larger component is positive.
When the two eigenvalues of ``M`` tie (``S ∝ P``, e.g. one point, or all points equal) every direction
is optimal and the drawn angle is the direction, as in the ray rule.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np

QueryRule = Literal["exact", "ray"]
RULES: tuple[QueryRule, ...] = ("exact", "ray")

_GRID = 241  # radii tried by the ray rule before its local refinement
_TIE_RTOL = 1e-9  # eigenvalues of M this close (relative) count as a tie: any direction is optimal


@dataclass(frozen=True, eq=False)
class ExactQuery:
    """The closed-form Eq. 2 maximiser of one model, up to the drawn angle.

    Everything but the sign of the direction (or, on a tie, the direction) depends on the model
    alone, so a model computes it once (``ExactQuery.of``) and each query only applies the angle.

    Attributes:
        mean: the model's mean (cm).
        chol: ``L``, the Cholesky factor of the model's covariance ``Σ = S + P``.
        m_mat: ``M = Lᵀ B⁻¹ L``, symmetrised.
        direction: ``v``, the top eigenvector of ``M`` signed so that its larger component is
            positive, or ``None`` when the two eigenvalues tie (every direction is optimal).
        det_b: ``|B|``.
        det_cov: ``|Σ|``.
        n: the number of points behind ``S`` (a weighted count when points are down-weighted).
    """

    mean: np.ndarray
    chol: np.ndarray
    m_mat: np.ndarray
    direction: np.ndarray | None
    det_b: float
    det_cov: float
    n: float

    @classmethod
    def of(cls, mean: np.ndarray, sample_cov: np.ndarray, prior: np.ndarray, n: float) -> ExactQuery:
        """The plan of the model with ``mean``, sample covariance ``S`` (cm²), diagonal prior floor
        ``P`` (cm²) and ``n`` > 0 points behind ``S``."""
        cov = sample_cov + prior
        chol = np.linalg.cholesky(cov)
        shrunk = (n / (n + 1)) * sample_cov + prior  # B: Σ' without the new point's own term
        m_mat = chol.T @ np.linalg.solve(shrunk, chol)
        m_mat = 0.5 * (m_mat + m_mat.T)  # symmetric in exact arithmetic; make eigh see it so
        eigvals, eigvecs = np.linalg.eigh(m_mat)
        direction = None
        if not eigvals[1] - eigvals[0] <= _TIE_RTOL * eigvals[1]:
            v = eigvecs[:, 1]
            direction = v if v[int(np.argmax(np.abs(v)))] > 0 else -v  # eigh's sign is arbitrary: fix one
        return cls(mean, chol, m_mat, direction, float(np.linalg.det(shrunk)), float(np.linalg.det(cov)), n)

    def point(self, angle: float, theta_dist: float) -> tuple[np.ndarray, float]:
        """The query point (cm) for the drawn ``angle`` in [0, 2π) and its Mahalanobis radius ``r``
        (``0 ≤ r ≤ theta_dist``)."""
        if self.direction is None:
            u = np.array([np.cos(angle), np.sin(angle)])
        else:
            u = self.direction if angle < np.pi else -self.direction
        lam = float(u @ self.m_mat @ u)
        n = self.n
        a = self.det_b - self.det_cov
        b = (n / (n + 1) ** 2) * self.det_b * lam
        t_star = 2.0 - a / b
        r = min(float(theta_dist), float(np.sqrt(max(t_star, 0.0))))
        return self.mean + r * (self.chol @ u), r


def ray_query(
    utility: Callable[[np.ndarray], np.ndarray], mean: np.ndarray, cov: np.ndarray, angle: float, theta_dist: float
) -> tuple[np.ndarray, float]:
    """The ray rule: the best radius along the whitened ray at ``angle`` (not the disk's maximiser).

    Along the ray ``mean + r·L·(cos angle, sin angle)`` the radius maximising ``utility`` is found on a
    grid, refined on a finer grid between the best point's neighbours, and finished with the vertex of
    the parabola through the best three.

    Returns:
        The query point (cm) and its Mahalanobis radius.
    """
    chol = np.linalg.cholesky(cov)
    direction = chol @ np.array([np.cos(angle), np.sin(angle)])

    def along(r: np.ndarray) -> np.ndarray:
        return mean + np.outer(r, direction)

    r = _argmax_along(lambda rs: utility(along(rs)), 0.0, theta_dist)
    return along(np.array([r]))[0], r


def _argmax_along(f: Callable[[np.ndarray], np.ndarray], lo: float, hi: float) -> float:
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
