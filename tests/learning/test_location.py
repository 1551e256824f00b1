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



# -- the robust rule: down-weighting a far "yes" ----------------------------------------------------
GOOD = [(0.0, 23.0), (2.0, 23.0), (-1.0, 23.5), (1.0, 22.5), (0.5, 23.2), (1.5, 22.8)]
GOOD_TRUSTED = [True, True, False, False, False, False]  # two demonstrations, then four "yes" answers
WRONG = (15.0, 30.0)  # a wrong "yes" far from every good point


def answered(points, trusted, outlier_radius):
    m = LocationModel.empty(PRIOR, outlier_radius)
    for p, t in zip(points, trusted, strict=True):
        m = m.with_point(p, trusted=t)
    return m


def test_a_far_wrong_yes_moves_the_mean_much_less_with_the_rule_on():
    good_mean = np.mean(GOOD, axis=0)
    off = answered([*GOOD, WRONG], [*GOOD_TRUSTED, False], None)
    on = answered([*GOOD, WRONG], [*GOOD_TRUSTED, False], 3.0)
    shift_off = float(np.linalg.norm(off.mean - good_mean))
    shift_on = float(np.linalg.norm(on.mean - good_mean))
    assert shift_off == pytest.approx(np.linalg.norm(np.subtract(WRONG, good_mean)) / 7)  # ≈ 2.25 cm
    assert shift_on < 0.05 * shift_off
    # The spread it adds stays bounded (w·d² = k²): Σ_xx ≈ 2.9 cm² (0.97 from the good points, 1 prior,
    # ≈ 0.95 from the far one) against ≈ 27 cm² with the rule off.
    assert on.cov[0, 0] < 3.5 < 25.0 < off.cov[0, 0]


def test_the_weight_of_a_far_point_is_k_over_its_leave_one_out_distance_squared():
    on = answered([*GOOD, WRONG], [*GOOD_TRUSTED, False], 3.0)
    others = np.asarray(GOOD)
    cov = np.cov(others.T, bias=True) + np.diag(np.square(PRIOR))
    x = np.subtract(WRONG, others.mean(axis=0))
    d = np.sqrt(x @ np.linalg.inv(cov) @ x)
    assert on.weights[-1] == pytest.approx((3.0 / d) ** 2, rel=1e-12)
    assert on.weights[:-1].tolist() == [1.0] * 6
    assert on.effective_n == pytest.approx(6 + (3.0 / d) ** 2)


def test_without_outliers_the_rule_changes_nothing():
    off = answered(GOOD, GOOD_TRUSTED, None)
    on = answered(GOOD, GOOD_TRUSTED, 3.0)
    assert not on.weighted
    assert on.mean.tolist() == off.mean.tolist()
    assert on.cov.tolist() == off.cov.tolist()
    rng_on, rng_off = np.random.default_rng(1), np.random.default_rng(1)
    assert on.query_point(rng_on, THETA)[0].tolist() == off.query_point(rng_off, THETA)[0].tolist()


def test_the_rule_is_off_by_default():
    m = model([*GOOD, WRONG])
    assert m.outlier_radius is None and not m.weighted
    assert m.mean.tolist() == pytest.approx(np.mean([*GOOD, WRONG], axis=0).tolist())


def test_a_far_demonstration_is_never_down_weighted():
    on = answered([*GOOD, WRONG], [*GOOD_TRUSTED, True], 3.0)
    assert not on.weighted
    assert on.mean.tolist() == pytest.approx(np.mean([*GOOD, WRONG], axis=0).tolist())


def test_too_few_other_points_cannot_outvote_one():
    # One demonstration and one far "yes": the model of the other is the prior around one point.
    on = answered([(0.0, 23.0), WRONG], [True, False], 3.0)
    assert not on.weighted


def test_with_point_keeps_the_rule_and_records_who_said_so():
    m = LocationModel.empty(PRIOR, 2.5).with_point((0.0, 1.0)).with_point((1.0, 1.0), trusted=False)
    assert m.outlier_radius == 2.5
    assert m.trusted_mask.tolist() == [True, False]


def test_a_non_positive_outlier_radius_is_refused():
    with pytest.raises(AltlError, match="outlier radius"):
        LocationModel.empty(PRIOR, 0.0)
