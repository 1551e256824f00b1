"""How close each location query rule comes to the maximum of Eq. 2 over the disk, and what it costs.

For many seeded random location models, the brute-force maximum of ``U`` over the whole whitened disk
of radius θ_dist is found on a fine polar grid (radii × angles), and each rule's point is scored as
``U(rule's point) / U(brute-force maximum)``. A share a hair above 1 means the rule beat the grid.
Two families of models:

- ``session``: what a session meets — two demonstrations at one height, then 0–6 accepted points
  spread as a "yes" to earlier queries would be, prior (1.0, 0.5) cm, θ_dist = 3;
- ``random``: 1–8 correlated points of random spread, random prior floors, θ_dist in [1, 5].

The time per query point is the median wall-clock time of ``LocationModel.query_point`` over the models.

    python benchmarks/bench_location.py [--quick] [--json FILE]   # about 3 min; --quick about 5 s
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterator
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import machine, median, print_machine, print_table, time_calls, write_json  # noqa: E402

from altl.learning.location import LocationModel  # noqa: E402
from altl.learning.location_query import RULES  # noqa: E402

PRIOR = (1.0, 0.5)
THETA = 3.0


def session_models(count: int, rng: np.random.Generator) -> Iterator[tuple[LocationModel, float]]:
    """Two level demonstrations, then accepted points scattered around them (x std 3, z std 1 cm)."""
    for _ in range(count):
        z = float(rng.uniform(20.0, 30.0))
        m = LocationModel.empty(PRIOR)
        for x in rng.normal(0.0, 3.0, size=2):
            m = m.with_point((float(x), z))
        for _ in range(int(rng.integers(0, 7))):
            m = m.with_point((float(rng.normal(0.0, 3.0)), z + float(rng.normal(0.0, 1.0))), trusted=False)
        yield m, THETA


def random_models(count: int, rng: np.random.Generator) -> Iterator[tuple[LocationModel, float]]:
    for _ in range(count):
        n = int(rng.integers(1, 9))
        prior = (float(rng.uniform(0.2, 3.0)), float(rng.uniform(0.2, 3.0)))
        mix = rng.normal(size=(2, 2)) * rng.uniform(0.1, 4.0)
        m = LocationModel.empty(prior)
        for p in rng.normal(size=(n, 2)) @ mix:
            m = m.with_point((float(p[0]), float(p[1])))
        yield m, float(rng.uniform(1.0, 5.0))


def brute_force_max(m: LocationModel, theta: float, n_r: int, n_a: int) -> float:
    radii = np.linspace(0.0, theta, n_r)
    angles = np.linspace(0.0, 2 * np.pi, n_a, endpoint=False)
    r, a = np.meshgrid(radii, angles)
    w = np.stack([(r * np.cos(a)).ravel(), (r * np.sin(a)).ravel()], axis=1)
    return float(m.utility(m.mean + w @ np.linalg.cholesky(m.cov).T).max())


def measure(family: str, models: list[tuple[LocationModel, float]], grid: tuple[int, int]) -> list[list]:
    shares: dict[str, list[float]] = {rule: [] for rule in RULES}
    times: dict[str, list[float]] = {rule: [] for rule in RULES}
    for k, (m, theta) in enumerate(models):
        best = brute_force_max(m, theta, *grid)
        for rule in RULES:
            point, _ = m.query_point(np.random.default_rng(k), theta, rule=rule)
            shares[rule].append(float(m.utility(point)[0]) / best)
            times[rule].extend(
                time_calls(lambda m=m, theta=theta, rule=rule: m.query_point(np.random.default_rng(0), theta, rule),
                           repeats=3)
            )
    rows = []
    for rule in RULES:
        s = np.asarray(shares[rule])
        shares_row = [f"{x:.4f}" for x in (np.median(s), np.percentile(s, 10), s.min())]
        rows.append([family, rule, len(models), *shares_row, median(times[rule]) * 1e6])
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer models, a coarser grid (a smoke run)")
    parser.add_argument("--seed", type=int, default=0, help="draws other models (0: those of the docs)")
    parser.add_argument("--json", help="write the figures to this file")
    args = parser.parse_args()
    count, grid = (50, (201, 360)) if args.quick else (200, (401, 1440))
    info = machine()
    print_machine(info)
    rows = measure("session", list(session_models(count, np.random.default_rng([1, args.seed] if args.seed else 1))),
                   grid)
    rows += measure("random", list(random_models(count, np.random.default_rng([2, args.seed] if args.seed else 2))),
                    grid)
    headers = ["models", "rule", "n", "median share", "10th pct", "min share", "µs / query"]
    print_table(headers, rows, title=f"share of the brute-force maximum of U ({grid[0]} radii × {grid[1]} angles)")
    write_json(args.json, {"machine": info, "grid": list(grid), "rows": [dict(zip(headers, r, strict=True))
                                                                         for r in rows]})


if __name__ == "__main__":
    main()
