"""The expectations model: the floored Gaussian and the Eq. 2 location query."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.stats import multivariate_normal

from altl.errors import AltlError
from altl.learning.location import LocationModel

PRIOR = (1.0, 0.5)  # cm
THETA = 3.0


def model(points, prior=PRIOR) -> LocationModel:
    m = LocationModel.empty(prior)
    for p in points:
        m = m.with_point(p)
    return m


TWO = [(0.0, 23.0), (2.0, 23.0)]  # two demonstrations at the same height: a singular sample cov
THREE = [(0.0, 0.0), (1.0, 1.0), (2.0, 5.0)]


def test_empty_model_has_no_mean_and_the_prior_as_covariance():
    m = LocationModel.empty(PRIOR)
    assert m.n == 0
    assert m.cov.tolist() == [[1.0, 0.0], [0.0, 0.25]]
    with pytest.raises(AltlError):
        _ = m.mean


def test_one_point_gives_its_mean_and_the_prior():
    m = model([(1.5, 24.0)])
    assert m.mean.tolist() == [1.5, 24.0]
    assert m.cov.tolist() == [[1.0, 0.0], [0.0, 0.25]]


def test_two_level_points_get_the_prior_floor_on_a_singular_sample_cov():
    # ML sample cov [[1, 0], [0, 0]] (singular) + diag(1, 0.25).
    m = model(TWO)
    assert m.mean.tolist() == [1.0, 23.0]
    np.testing.assert_allclose(m.cov, [[2.0, 0.0], [0.0, 0.25]], atol=1e-12)
    assert np.linalg.det(m.cov) == pytest.approx(0.5)


def test_covariance_is_ml_sample_cov_plus_prior_squared():
    # mean (1, 2); deviations (−1, −2), (0, −1), (1, 3): Sxx = 2/3, Szz = 14/3, Sxz = 5/3.
    m = model(THREE)
    assert m.mean.tolist() == pytest.approx([1.0, 2.0])
    np.testing.assert_allclose(m.cov, [[2 / 3 + 1.0, 5 / 3], [5 / 3, 14 / 3 + 0.25]], atol=1e-12)


def test_updates_leave_the_old_model_alone():
    m = model(TWO)
    m.with_point((5.0, 30.0))
    assert m.n == 2 and m.mean.tolist() == [1.0, 23.0]


def test_mahalanobis_against_direct_formula():
    m = model(THREE)
    q = np.array([[2.5, 0.5], [1.0, 2.0], [-3.0, 7.0]])
    inv = np.linalg.inv(m.cov)
    want = [np.sqrt((p - m.mean) @ inv @ (p - m.mean)) for p in q]
    assert m.mahalanobis(q).tolist() == pytest.approx(want, abs=1e-12)
    # On the two-demo model (x std √2, z std 0.5), one step of 0.5 cm up is distance 1.
    assert float(model(TWO).mahalanobis(np.array([1.0, 23.5]))[0]) == pytest.approx(1.0)


def _direct_utility(points, prior, q) -> float:
    """Eq. 2 the slow way: build D ∪ {q} and take both determinants."""
    d = np.asarray(points, dtype=float)
    p2 = np.diag(np.square(prior))
    cov = np.cov(d.T, bias=True) + p2
    dq = np.vstack([d, q])
    cov_q = np.cov(dq.T, bias=True) + p2
    density = multivariate_normal(d.mean(axis=0), cov).pdf(q)
    return float(density * (np.linalg.det(cov_q) - np.linalg.det(cov)))


@pytest.mark.parametrize("points", [TWO, THREE], ids=["two", "three"])
def test_utility_matches_direct_determinants(points):
    m = model(points)
    rng = np.random.default_rng(7)
    qs = m.mean + rng.normal(scale=2.0, size=(12, 2))
    got = m.utility(qs)
    want = [_direct_utility(points, PRIOR, q) for q in qs]
    assert got.tolist() == pytest.approx(want, rel=1e-9, abs=1e-15)


def test_utility_at_the_mean_is_negative_and_away_from_it_positive():
    # A point at the mean shrinks the spread (n/(n+1) of S), a far-ish one grows it.
    m = model(TWO)
    assert float(m.utility(m.mean)[0]) < 0
    assert float(m.utility(m.mean + np.array([0.0, 1.0]))[0]) > 0


@pytest.mark.parametrize("points", [TWO, THREE], ids=["two", "three"])
@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_query_point_lies_within_theta_dist(points, seed):
    m = model(points)
    point, deviation = m.query_point(np.random.default_rng(seed), THETA)
    radius = float(m.mahalanobis(point)[0])
    assert 0.0 <= deviation <= 1.0 + 1e-12
    assert radius == pytest.approx(deviation * THETA, abs=1e-9)


@pytest.mark.parametrize("points", [TWO, THREE], ids=["two", "three"])
@pytest.mark.parametrize("seed", [0, 5])
def test_query_point_maximises_utility_along_its_ray(points, seed):
    m = model(points)
    point, deviation = m.query_point(np.random.default_rng(seed), THETA)
    direction = (point - m.mean) / (deviation * THETA)  # one Mahalanobis unit along the ray
    radii = np.linspace(0.0, THETA, 3001)
    ray = m.mean + np.outer(radii, direction)
    best = float(m.utility(point)[0])
    assert best > 0
    assert float(m.utility(ray).max()) <= best * (1 + 1e-9)


def test_query_point_is_the_same_for_the_same_seed():
    m = model(THREE)
    p1, d1 = m.query_point(np.random.default_rng(42), THETA)
    p2, d2 = m.query_point(np.random.default_rng(42), THETA)
    assert p1.tolist() == p2.tolist() and d1 == d2


def test_query_point_direction_varies_with_the_seed():
    m = model(TWO)
    chol_inv = np.linalg.inv(np.linalg.cholesky(m.cov))
    angles = set()
    for seed in range(10):
        point, _ = m.query_point(np.random.default_rng(seed), THETA)
        w = chol_inv @ (point - m.mean)  # back in the whitened plane
        angles.add(round(float(np.arctan2(w[1], w[0])), 6))
    assert len(angles) == 10
