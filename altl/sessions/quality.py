"""How good a session's learned location models are, against the ground truth (in its run JSON)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from scipy.stats import norm

from altl.core.domain import Expectation

if TYPE_CHECKING:
    from altl.sessions.runs import SessionResult

# A fixed 20 × 20 grid of standard-normal quantiles: the acceptance share is a deterministic
# quadrature, so it draws nothing from any generator.
_Q = norm.ppf((np.arange(20) + 0.5) / 20)
_GRID = np.array([(a, b) for a in _Q for b in _Q])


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
    """Share of placements drawn from the learned model that the oracle would accept."""
    pts = mean + _GRID @ np.linalg.cholesky(cov).T
    d = np.hypot((pts[:, 0] - truth.mean[0]) / truth.std[0], (pts[:, 1] - truth.mean[1]) / truth.std[1])
    return float(np.mean(d <= radius))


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
