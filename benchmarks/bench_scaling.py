"""How query-selection time grows with attributes, objects and actions (issue point (c)).

One variable at a time, around two anchors — (8 actions, 12 objects, 8 attributes) and
(16, 32, 16) — in the state with the largest version spaces: one demonstration per action, so
|V_i| = 2^m − 1. A selection is ``Learner.pairing`` + ``Learner.candidates`` + the paper strategy's
choice (see ``bench_selection.py``). Growth is summarised by a fitted exponent: for attributes the
slope of log2(time) against m (1.0 means the time doubles with every attribute, like |V_i|); for
objects and actions the slope of log(time) against log(n) (1.0 means linear).

    python benchmarks/bench_scaling.py [--quick] [--json FILE]
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import machine, make_world, median, print_machine, print_table, select, time_calls, write_json  # noqa: E402

from altl.learning.strategies import get_strategy  # noqa: E402

ANCHORS = {"small": (8, 12, 8), "large": (16, 32, 16)}
SWEEPS = {
    "attributes": [4, 6, 8, 10, 12, 14, 16],
    "objects": [4, 8, 12, 16, 24, 32],
    "actions": [2, 4, 8, 12, 16],
}


def measure(a: int, o: int, m: int, seed: int, budget_s: float, min_calls: int) -> dict:
    w = make_world(a, o, m, seed, 0)
    strategy = get_strategy("paper")
    rng = np.random.default_rng(0)
    times = time_calls(lambda: select(w.learner, w.scene, strategy, rng), min_calls, budget_s)
    pair = time_calls(lambda: w.learner.pairing(w.scene), max(3, min_calls // 2))
    cand = time_calls(lambda: w.learner.candidates(w.scene), max(3, min_calls // 2))
    return {"actions": a, "objects": o, "attributes": m, "V": sum(w.sizes), "median_ms": 1e3 * median(times),
            "min_ms": 1e3 * min(times), "calls": len(times), "pairing_ms": 1e3 * median(pair),
            "candidates_ms": 1e3 * median(cand)}


def exponent(xs: list[float], ts: list[float], log_x: bool) -> float:
    x = np.log2(np.asarray(xs, dtype=float)) if log_x else np.asarray(xs, dtype=float)
    return float(np.polyfit(x, np.log2(np.asarray(ts, dtype=float)), 1)[0])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="the small anchor only, shorter timing")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", metavar="FILE", help="write every figure as JSON")
    args = ap.parse_args(argv)
    info = machine()
    print_machine(info)
    budget = 0.3 if args.quick else 1.5
    min_calls = 5 if args.quick else 15
    anchors = {"small": ANCHORS["small"]} if args.quick else ANCHORS
    results: dict[str, dict[str, list[dict]]] = {}
    fits: dict[str, dict[str, float]] = {}
    for name, (a0, o0, m0) in anchors.items():
        results[name], fits[name] = {}, {}
        for var, values in SWEEPS.items():
            rows, out = [], []
            for v in values:
                a, o, m = {"attributes": (a0, o0, v), "objects": (a0, v, m0), "actions": (v, o0, m0)}[var]
                r = measure(a, o, m, args.seed, budget, min_calls)
                out.append(r)
            for k, r in enumerate(out):
                growth = r["median_ms"] / out[k - 1]["median_ms"] if k else float("nan")
                rows.append([r[var], str((r["actions"], r["objects"], r["attributes"])), r["V"], r["median_ms"],
                             r["min_ms"], r["pairing_ms"], r["candidates_ms"], growth])
            xs, ts = [r[var] for r in out], [r["median_ms"] for r in out]
            fit = exponent(xs, ts, log_x=var != "attributes")
            tail = exponent(xs[-3:], ts[-3:], log_x=var != "attributes")
            results[name][var] = out
            fits[name][var] = fit
            fits[name][var + "_last3"] = tail
            unit = "log2(time) per attribute" if var == "attributes" else f"time ∝ {var}^k, k"
            print_table(
                [var, "actions, objects, attributes", "Σ|V_i|", "median ms", "min ms", "pairing ms", "candidates ms",
                 "× previous"],
                rows, f"selection time vs {var}, around ({a0}, {o0}, {m0}); fitted {unit} = {fit:.2f} "
                f"(last three points: {tail:.2f})",
            )
    info["loadavg_at_end"] = [round(x, 2) for x in os.getloadavg()]
    print(f"\nload average at the end: {info['loadavg_at_end']}")
    write_json(args.json, {"benchmark": "scaling", "quick": args.quick, "machine": info, "results": results,
                           "fits": fits})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
