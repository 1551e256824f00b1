"""Location quality: the Hellinger distance and the accepted share, against values found another way."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from scipy.stats import multivariate_normal

from altl.core.domain import Expectation
from altl.core.options import Options
from altl.learning.learner import Learner
from altl.sessions.quality import accepted_share, hellinger, location_quality
from altl.sessions.replay import replay

# The sandwich's bottom bread: x ~ N(0, 5²), z ~ N(22.96, 2²), in cm.
TRUTH = Expectation(mean=(0.0, 22.96), std=(5.0, 2.0))
TRUTH_COV = np.diag([25.0, 4.0])

# The self-share has a closed form (1 − exp(−r²/2)); the Monte Carlo cases add their sampling error.
SHARE_TOLERANCE = 1e-6  # the quadrature is exact to about 1e-9 on these models


def _hellinger_by_quadrature(mean: np.ndarray, cov: np.ndarray, truth: Expectation) -> float:
    """H = sqrt(1 - ∫ sqrt(p q)) with the integral summed over a fine grid (scipy's densities)."""
    mt, st = np.asarray(truth.mean), np.asarray(truth.std)
    spread = np.maximum(np.sqrt(np.diag(cov)), st)
    lo = np.minimum(mean, mt) - 9 * spread
    hi = np.maximum(mean, mt) + 9 * spread
    xs = np.linspace(lo[0], hi[0], 401)
    zs = np.linspace(lo[1], hi[1], 401)
    gx, gz = np.meshgrid(xs, zs, indexing="ij")
    pts = np.stack([gx.ravel(), gz.ravel()], axis=1)
    p = multivariate_normal(mean, cov).pdf(pts)
    q = multivariate_normal(mt, np.diag(st**2)).pdf(pts)
    bc = np.sum(np.sqrt(p * q)) * (xs[1] - xs[0]) * (zs[1] - zs[0])
    return math.sqrt(max(0.0, 1.0 - bc))


# -- Hellinger ---------------------------------------------------------------------------------------

def test_hellinger_of_the_truth_itself_is_zero():
    assert hellinger(np.array(TRUTH.mean), TRUTH_COV, TRUTH) == pytest.approx(0.0, abs=1e-7)


def test_hellinger_of_a_mean_one_std_off_in_x_is_worked_by_hand():
    # Equal covariances, means 1σ apart along x: BC = exp(-1²/8), so H = sqrt(1 - e^(-1/8)) = sqrt(0.117503) = 0.342787.
    h = hellinger(np.array([5.0, 22.96]), TRUTH_COV, TRUTH)
    assert h == pytest.approx(0.342787, abs=1e-6)


def test_hellinger_of_a_doubled_x_spread_is_worked_by_hand():
    # Same means; x std 10 instead of 5, z equal: BC = sqrt(2·5·10 / (5² + 10²)) = sqrt(0.8),
    # so H = sqrt(1 - 0.894427) = 0.324920.
    h = hellinger(np.array([0.0, 22.96]), np.diag([100.0, 4.0]), TRUTH)
    assert h == pytest.approx(0.324920, abs=1e-6)


def test_hellinger_of_a_far_away_model_approaches_one():
    h = hellinger(np.array([60.0, 60.0]), np.diag([1.0, 0.25]), TRUTH)
    assert 0.999999 < h <= 1.0


@pytest.mark.parametrize(("mean", "cov"), [
    ((3.0, 24.0), ((9.0, 1.5), (1.5, 1.0))),          # correlated, narrower, shifted
    ((-2.3, 26.4), ((4.86, 0.0), (0.0, 0.25))),       # a learned cheese model against the bread
    ((6.0, 22.0), ((16.0, -2.0), (-2.0, 2.0))),       # negatively correlated
    ((0.0, 22.96), ((100.0, 0.0), (0.0, 16.0))),      # twice as wide everywhere
])
def test_hellinger_matches_numerical_integration(mean, cov):
    mean, cov = np.array(mean), np.array(cov)
    assert hellinger(mean, cov, TRUTH) == pytest.approx(_hellinger_by_quadrature(mean, cov, TRUTH), abs=1e-6)


def test_hellinger_is_symmetric_between_two_diagonal_gaussians():
    other = Expectation(mean=(4.0, 25.0), std=(3.0, 1.0))
    there = hellinger(np.array(other.mean), np.diag(np.square(other.std)), TRUTH)
    back = hellinger(np.array(TRUTH.mean), TRUTH_COV, other)
    assert there == pytest.approx(back, abs=1e-12)
    assert 0.0 < there < 1.0


# -- accepted share ----------------------------------------------------------------------------------

def _self_share(radius: float) -> float:
    return accepted_share(np.array(TRUTH.mean), TRUTH_COV, TRUTH, radius)


@pytest.mark.parametrize("radius", [1.75, 2.0])
def test_share_of_the_truth_within_its_own_radius_is_one_minus_exp(radius):
    # A 2-D standard normal's squared radius is χ²₂, so P(r ≤ R) = 1 − exp(−R²/2): 0.8647 at R = 2.
    assert _self_share(radius) == pytest.approx(1 - math.exp(-radius**2 / 2), abs=SHARE_TOLERANCE)


@pytest.mark.parametrize("radius", [1.0, 2.5])
def test_share_of_the_truth_is_accurate_at_other_radii(radius):
    assert _self_share(radius) == pytest.approx(1 - math.exp(-radius**2 / 2), abs=SHARE_TOLERANCE)


def test_share_beyond_three_std_still_counts_the_tails():
    assert _self_share(3.0) < 1 - math.exp(-9 / 2) + SHARE_TOLERANCE / 2


def test_share_is_zero_for_a_model_far_from_the_truth():
    assert accepted_share(np.array([40.0, 60.0]), np.diag([1.0, 0.25]), TRUTH, 2.0) == 0.0


def test_share_grows_with_the_radius():
    shares = [_self_share(r) for r in (0.5, 1.0, 1.5, 2.0, 2.5)]
    assert shares == sorted(shares) and shares[0] < shares[-1]


def _monte_carlo_share(mean: np.ndarray, cov: np.ndarray, radius: float, n: int) -> tuple[float, float]:
    """Share of ``n`` seeded draws accepted, and four standard errors of that estimate."""
    pts = np.random.default_rng(20240611).multivariate_normal(mean, cov, size=n)
    d = np.hypot((pts[:, 0] - TRUTH.mean[0]) / TRUTH.std[0], (pts[:, 1] - TRUTH.mean[1]) / TRUTH.std[1])
    p = float(np.mean(d <= radius))
    return p, 4 * math.sqrt(max(p * (1 - p), 1 / n) / n)


@pytest.mark.parametrize(("mean", "cov"), [
    ((3.0, 24.0), ((9.0, 1.5), (1.5, 1.0))),
    ((-2.3, 22.9), ((4.86, 0.0), (0.0, 0.25))),
    ((6.0, 22.0), ((16.0, -2.0), (-2.0, 2.0))),
    ((8.0, 25.0), ((4.0, 0.0), (0.0, 1.0))),
    ((0.0, 22.96), ((100.0, 0.0), (0.0, 16.0))),  # twice as wide as the truth
])
def test_share_matches_seeded_monte_carlo(mean, cov):
    mean, cov = np.array(mean), np.array(cov)
    expected, sampling_error = _monte_carlo_share(mean, cov, 2.0, n=400_000)
    assert accepted_share(mean, cov, TRUTH, 2.0) == pytest.approx(expected, abs=SHARE_TOLERANCE + sampling_error)


# -- over a session ----------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def sandwich_result():
    return replay(Path(__file__).resolve().parents[2] / "sessions" / "paper-sandwich.mcap").result


def test_location_quality_of_a_session_matches_integration_per_action(sandwich_result):
    quality = location_quality(sandwich_result)
    task, learner = sandwich_result.config.task, sandwich_result.learner
    expected = [_hellinger_by_quadrature(loc.mean, loc.cov, a.expectation)
                for a, loc in zip(task.actions, learner.locations, strict=True)]
    assert quality["per_action_hellinger"] == pytest.approx(expected, abs=1e-6)
    assert quality["hellinger"] == pytest.approx(sum(expected) / len(expected), abs=1e-6)
    assert 0.9 <= quality["accepted_share"] <= 1.0  # the oracle accepted most of the robot's placements


def test_location_quality_is_none_before_any_demonstration(sandwich_result):
    untaught = replace(sandwich_result, learner=Learner.start(sandwich_result.config.task, Options()))
    assert location_quality(untaught) is None
