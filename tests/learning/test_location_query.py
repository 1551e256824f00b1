"""The Eq. 2 location query: the closed-form ("exact") rule against a brute-force search of the disk,
its degenerate cases, and the recorded ray rule."""

from __future__ import annotations

import numpy as np
import pytest

from altl.errors import AltlError
from altl.learning.location import LocationModel

PRIOR = (1.0, 0.5)  # cm
THETA = 3.0
TWO = [(0.0, 23.0), (2.0, 23.0)]  # S = diag(1, 0): Σ = diag(2, 0.25), B = diag(5/3, 0.25)
THREE = [(0.0, 0.0), (1.0, 1.0), (2.0, 5.0)]


def model(points, prior=PRIOR, trusted=None, outlier_radius=None) -> LocationModel:
    m = LocationModel.empty(prior, outlier_radius)
    for k, p in enumerate(points):
        m = m.with_point(p, trusted=True if trusted is None else trusted[k])
    return m


def whitened(m: LocationModel, point: np.ndarray) -> np.ndarray:
    """The point in the whitened plane of the model: w = L⁻¹(q − μ)."""
    return np.linalg.solve(np.linalg.cholesky(m.cov), point - m.mean)


def brute_force_max(m: LocationModel, theta: float, n_r: int = 201, n_a: int = 360) -> float:
    """The largest U on a polar grid covering the whole whitened disk of radius ``theta``."""
    radii = np.linspace(0.0, theta, n_r)
    angles = np.linspace(0.0, 2 * np.pi, n_a, endpoint=False)
    r, a = np.meshgrid(radii, angles)
    w = np.stack([(r * np.cos(a)).ravel(), (r * np.sin(a)).ravel()], axis=1)
    return float(m.utility(m.mean + w @ np.linalg.cholesky(m.cov).T).max())


def random_models(count: int, seed: int):
    """Random models: 1–8 correlated points, random prior floors and θ_dist (some tiny)."""
    rng = np.random.default_rng(seed)
    for _ in range(count):
        n = int(rng.integers(1, 9))
        prior = (float(rng.uniform(0.2, 3.0)), float(rng.uniform(0.2, 3.0)))
        mix = rng.normal(size=(2, 2)) * rng.uniform(0.1, 4.0)
        points = rng.normal(size=(n, 2)) @ mix + rng.uniform(-20, 20, size=2)
        yield model(points, prior), float(rng.uniform(0.3, 5.0))


def test_exact_rule_reaches_the_brute_force_maximum_over_the_disk():
    for k, (m, theta) in enumerate(random_models(150, seed=11)):
        point, deviation = m.query_point(np.random.default_rng(k), theta, rule="exact")
        best = brute_force_max(m, theta)
        got = float(m.utility(point)[0])
        assert got >= best - 1e-9 * abs(best), (k, m.n, theta, got, best)
        assert 0.0 <= deviation <= 1.0 + 1e-12
        assert float(m.mahalanobis(point)[0]) == pytest.approx(deviation * theta, abs=1e-9)


def test_exact_rule_reaches_the_maximum_on_a_down_weighted_model():
    good = [(0.0, 23.0), (2.0, 23.0), (-1.0, 23.5), (1.0, 22.5), (0.5, 23.2)]
    m = model([*good, (15.0, 30.0)], trusted=[True, True, False, False, False, False], outlier_radius=3.0)
    assert m.weighted
    point, _ = m.query_point(np.random.default_rng(0), THETA, rule="exact")
    best = brute_force_max(m, THETA)
    assert float(m.utility(point)[0]) >= best - 1e-9 * abs(best)


def test_exact_rule_on_two_level_demos_by_hand():
    # M = L B⁻¹ L = diag(2·3/5, 0.25/0.25) = diag(1.2, 1): the top direction is x. |B| = 5/12, |Σ| = 1/2,
    # a = −1/12, b = c|B|λ = (2/9)(5/12)(1.2) = 1/9, t* = 2 − a/b = 2.75; q = μ ± √2.75·√2 along x.
    m = model(TWO)
    for seed in range(6):
        angle = np.random.default_rng(seed).uniform(0.0, 2 * np.pi)
        point, deviation = m.query_point(np.random.default_rng(seed), THETA, rule="exact")
        sign = 1.0 if angle < np.pi else -1.0
        assert point.tolist() == pytest.approx([1.0 + sign * np.sqrt(5.5), 23.0], abs=1e-12)
        assert deviation == pytest.approx(np.sqrt(2.75) / THETA, abs=1e-12)


def test_exact_rule_uses_both_signs_of_the_direction():
    m = model(TWO)
    sides = {np.sign(m.query_point(np.random.default_rng(s), THETA, rule="exact")[0][0] - 1.0) for s in range(8)}
    assert sides == {-1.0, 1.0}


def test_exact_rule_beats_the_ray_rule_where_the_direction_matters():
    m = model(TWO)
    ratios = []
    for seed in range(20):
        exact, _ = m.query_point(np.random.default_rng(seed), THETA, rule="exact")
        ray, _ = m.query_point(np.random.default_rng(seed), THETA, rule="ray")
        u_exact, u_ray = float(m.utility(exact)[0]), float(m.utility(ray)[0])
        assert u_ray <= u_exact * (1 + 1e-9)
        ratios.append(u_ray / u_exact)
    # Along whitened z (λ = 1) the best U is e^{−1.45}·2·(10/108) against e^{−1.375}·2/9 along x: 0.77.
    assert min(ratios) < 0.8


@pytest.mark.parametrize("points", [[(1.5, 24.0)], [(1.0, 2.0)] * 3], ids=["one point", "equal points"])
def test_a_tie_takes_the_drawn_direction_and_radius_sqrt2(points):
    # S = 0: B = Σ = P, M = I (every direction ties), a = 0, t* = 2.
    m = model(points)
    for seed in range(4):
        angle = np.random.default_rng(seed).uniform(0.0, 2 * np.pi)
        point, deviation = m.query_point(np.random.default_rng(seed), THETA, rule="exact")
        w = whitened(m, point)
        assert w.tolist() == pytest.approx([np.sqrt(2) * np.cos(angle), np.sqrt(2) * np.sin(angle)], abs=1e-12)
        assert deviation == pytest.approx(np.sqrt(2) / THETA)
        ray, _ = m.query_point(np.random.default_rng(seed), THETA, rule="ray")
        assert float(np.arctan2(*whitened(m, ray)[::-1])) == pytest.approx(float(np.arctan2(w[1], w[0])), abs=1e-9)


def test_a_disk_where_u_is_negative_everywhere_takes_its_boundary():
    # On TWO, U < 0 for r² < −a/b = 0.75; with θ = 0.5 the whole disk is negative and U rises to the edge.
    m = model(TWO)
    point, deviation = m.query_point(np.random.default_rng(0), 0.5, rule="exact")
    assert deviation == pytest.approx(1.0)
    u = float(m.utility(point)[0])
    assert u < 0
    assert u >= brute_force_max(m, 0.5) - 1e-12


@pytest.mark.parametrize("rule", ["exact", "ray"])
def test_no_query_point_without_points(rule):
    with pytest.raises(AltlError, match="no points"):
        LocationModel.empty(PRIOR).query_point(np.random.default_rng(0), THETA, rule=rule)


def test_an_unknown_rule_is_refused():
    with pytest.raises(AltlError, match="rule"):
        model(TWO).query_point(np.random.default_rng(0), THETA, rule="best")  # type: ignore[arg-type]


@pytest.mark.parametrize("rule", ["exact", "ray"])
@pytest.mark.parametrize("points", [TWO, THREE, [(1.5, 24.0)]], ids=["two", "three", "one"])
def test_each_rule_draws_exactly_one_uniform_angle(rule, points):
    rng = np.random.default_rng(3)
    model(points).query_point(rng, THETA, rule=rule)
    reference = np.random.default_rng(3)
    reference.uniform(0.0, 2 * np.pi)
    assert rng.random(5).tolist() == reference.random(5).tolist()


@pytest.mark.parametrize("rule", ["exact", "ray"])
def test_query_point_is_the_same_for_the_same_seed(rule):
    m = model(THREE)
    p1, d1 = m.query_point(np.random.default_rng(42), THETA, rule=rule)
    p2, d2 = m.query_point(np.random.default_rng(42), THETA, rule=rule)
    assert p1.tolist() == p2.tolist() and d1 == d2


def test_the_default_rule_is_the_recorded_ray_rule():
    m = model(THREE)
    default, _ = m.query_point(np.random.default_rng(9), THETA)
    ray, _ = m.query_point(np.random.default_rng(9), THETA, rule="ray")
    assert default.tolist() == ray.tolist()


@pytest.mark.parametrize("points", [TWO, THREE], ids=["two", "three"])
@pytest.mark.parametrize("seed", [0, 5])
def test_ray_rule_maximises_utility_along_its_ray(points, seed):
    m = model(points)
    point, deviation = m.query_point(np.random.default_rng(seed), THETA, rule="ray")
    assert float(m.mahalanobis(point)[0]) == pytest.approx(deviation * THETA, abs=1e-9)
    direction = (point - m.mean) / (deviation * THETA)  # one Mahalanobis unit along the ray
    ray = m.mean + np.outer(np.linspace(0.0, THETA, 3001), direction)
    best = float(m.utility(point)[0])
    assert best > 0
    assert float(m.utility(ray).max()) <= best * (1 + 1e-9)


def test_ray_rule_direction_varies_with_the_seed():
    m = model(TWO)
    angles = set()
    for seed in range(10):
        point, _ = m.query_point(np.random.default_rng(seed), THETA, rule="ray")
        w = whitened(m, point)
        angles.add(round(float(np.arctan2(w[1], w[0])), 6))
    assert len(angles) == 10
