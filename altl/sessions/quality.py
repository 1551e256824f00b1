"""How good a session's learned location models are, against the ground truth (in its run JSON)."""

from __future__ import annotations

import functools
from typing import TYPE_CHECKING, Any

import numpy as np

from altl.core.domain import Expectation

if TYPE_CHECKING:
    from altl.sessions.runs import SessionResult

# The acceptance share is a deterministic quadrature over the accepted disk (it draws nothing from
# any generator): Gauss–Legendre nodes in the radius, equally spaced angles (exact for periodic
# integrands), 48 × 96 points — accurate to about 1e-9 for the models a session learns.
_RADII, _RADIUS_WEIGHTS = np.polynomial.legendre.leggauss(48)
_ANGLES = np.linspace(0.0, 2 * np.pi, 96, endpoint=False)


def hellinger(mean: np.ndarray, cov: np.ndarray, truth: Expectation) -> float:
    """Hellinger distance between N(mean, cov) and the ground truth's Gaussian (0 same, 1 disjoint)."""
    m2 = np.asarray(truth.mean, dtype=float)
    c2 = np.diag(np.square(truth.std))
    avg = (cov + c2) / 2
    d = mean - m2
    coef = (np.linalg.det(cov) ** 0.25 * np.linalg.det(c2) ** 0.25) / np.sqrt(np.linalg.det(avg))
    bc = coef * np.exp(-0.125 * d @ np.linalg.solve(avg, d))
    return float(np.sqrt(max(0.0, 1.0 - bc)))


def accepted_share(mean: np.ndarray, cov: np.ndarray, truth: Expectation, radius: float) -> float:
    """Share of placements drawn from the learned model that the oracle would accept.

    That is the mass of N(mean, cov) inside the truth's accepted ellipse (Mahalanobis distance at
    most ``radius``). In the truth's whitened coordinates the ellipse is the disk of that radius and
    the model is N(a, B); the mass is the integral of that density over the disk, in polar
    coordinates.
    """
    scale = np.asarray(truth.std, dtype=float)
    a = (np.asarray(mean, dtype=float) - np.asarray(truth.mean, dtype=float)) / scale
    b = np.asarray(cov, dtype=float) / np.outer(scale, scale)
    r, x, z = _nodes(float(radius))
    dx, dz = x - a[0], z - a[1]
    inv = np.linalg.inv(b)
    # The quadratic form dᵀ B⁻¹ d at every node, term by term in the order einsum("...i,ij,...j")
    # sums them (so the same bits), without its general loop: this is most of a run's JSON time.
    q = ((dx * inv[0, 0] * dx + dx * inv[0, 1] * dz) + dz * inv[1, 0] * dx) + dz * inv[1, 1] * dz
    density = np.exp(-0.5 * q) / (2 * np.pi * np.sqrt(np.linalg.det(b)))
    ring = density.sum(axis=1) * (2 * np.pi / _ANGLES.size) * r  # ∫ dθ, times the Jacobian r
    return float(min(1.0, (ring * _RADIUS_WEIGHTS).sum() * radius / 2.0))


@functools.lru_cache(maxsize=8)
def _nodes(radius: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The quadrature's radii and the x and z of its nodes (radii × angles) for an accepted radius."""
    r = (_RADII + 1.0) * radius / 2.0  # Gauss–Legendre nodes mapped from [−1, 1] to [0, radius]
    x, z = r[:, None] * np.cos(_ANGLES)[None, :], r[:, None] * np.sin(_ANGLES)[None, :]
    for array in (r, x, z):
        array.setflags(write=False)
    return r, x, z


def location_quality(result: SessionResult) -> dict[str, Any] | None:
    """Mean Hellinger distance and acceptance share over the actions (``None`` before any demo)."""
    task, learner = result.config.task, result.learner
    if any(loc.n == 0 for loc in learner.locations):
        return None
    r = result.config.options.accept_radius
    hs, shares = [], []
    for action, loc in zip(task.actions, learner.locations, strict=True):
        hs.append(hellinger(loc.mean, loc.cov, action.expectation))
        shares.append(accepted_share(loc.mean, loc.cov, action.expectation, r))
    return {"hellinger": float(np.mean(hs)), "accepted_share": float(np.mean(shares)),
            "per_action_hellinger": hs}
