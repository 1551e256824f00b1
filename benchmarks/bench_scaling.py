"""How query-selection time and memory grow with attributes, objects and actions, cold and warm.

One variable at a time, around two anchors — (8 actions, 12 objects, 8 attributes) and
(16, 32, 16) — in the state with the largest version spaces: one demonstration per action, so
|V_i| = 2^m − 1. A selection is ``Learner.pairing`` + ``Learner.candidates`` + the paper strategy's
choice (see ``bench_selection.py``). Each point is measured two ways, beside each other:

* **cold**: a fresh state, nothing cached: the learner is rebuilt from the world's evidence
  (``Learner.start`` and ``observe``, not timed) before every timed selection, as a session's first
  selection after the demonstrations is;
* **warm**: the same state selected again, whatever it cached kept.

**Memory** is the tracemalloc peak of one cold selection above what was allocated when it started (numpy
reports its arrays to tracemalloc), in a separate run from the timed ones since tracing slows Python
code; *state* is what the fresh learner holds (tracemalloc's current size after building it). The
process's peak resident size (``ru_maxrss``) is printed at the end.

The attribute sweep goes up to ``--max-attributes`` (default: altl's limit, ``MAX_ATTRIBUTES`` = 24;
quick 16) and stops at the first point that is
not feasible: a cold selection (or building its state) over ``--cap`` seconds (default 60), or a
predicted next point over the cap or over ``--max-gib`` of memory (default 12 GiB, half this
machine's), predicted from the growth of the last step. Where it stops is printed.

Growth is summarised by a fitted exponent: for attributes the slope of log2(time) against m (1.0
means the time doubles with every attribute, like |V_i|); for objects and actions the slope of
log(time) against log(n) (1.0 means linear).

    python benchmarks/bench_scaling.py [--quick] [--json FILE] [--cap S] [--max-attributes M] [--sweeps S]
"""

from __future__ import annotations

import argparse
import gc
import os
import resource
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import World, machine, make_world, median, print_machine, print_table, select, time_calls, write_json  # noqa: E402,E501

from altl.core.limits import MAX_ATTRIBUTES  # noqa: E402
from altl.core.options import Options  # noqa: E402
from altl.learning.learner import Learner  # noqa: E402
from altl.learning.strategies import get_strategy  # noqa: E402

ANCHORS = {"small": (8, 12, 8), "large": (16, 32, 16)}
SWEEPS = {
    "attributes": [4, 6, 8, 10, 12, 14, 16, *range(17, MAX_ATTRIBUTES + 1)],  # altl's limit is the end
    "objects": [4, 8, 12, 16, 24, 32],
    "actions": [2, 4, 8, 12, 16],
}
QUICK_MAX_ATTRIBUTES = 16
MIB = 2**20


def fresh(world: World) -> Learner:
    """The world's learner rebuilt from its evidence: a state that has computed nothing yet."""
    learner = Learner.start(world.task, Options())
    for i, e in world.evidence:
        learner, _ = learner.observe(i, e)
    return learner


def memory(world: World) -> tuple[float, float]:
    """(state MiB, peak MiB of one cold selection above its start), by tracemalloc."""
    strategy, rng = get_strategy("paper"), np.random.default_rng(0)
    gc.collect()
    tracemalloc.start()
    learner = fresh(world)
    state = tracemalloc.get_traced_memory()[0]
    tracemalloc.reset_peak()
    select(learner, world.scene, strategy, rng)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    del learner
    gc.collect()
    return state / MIB, (peak - state) / MIB


def measure(a: int, o: int, m: int, seed: int, budget_s: float, min_calls: int, cold_calls: int) -> dict:
    t = time.perf_counter()
    w = make_world(a, o, m, seed, 0)
    build_s = time.perf_counter() - t
    strategy = get_strategy("paper")
    rng = np.random.default_rng(0)
    cold: list[float] = []
    for _ in range(cold_calls):
        learner = fresh(w)
        t = time.perf_counter()
        select(learner, w.scene, strategy, rng)
        cold.append(time.perf_counter() - t)
        if cold[-1] > 1.0:  # one is enough above a second (and the state is big)
            break
        del learner
    # warm: the state whose selection was just timed cold, selected again
    slow = cold[0] > 0.2
    warm = time_calls(lambda: select(w.learner, w.scene, strategy, rng), 2 if slow else min_calls,
                      0.0 if slow else budget_s)
    pair = time_calls(lambda: w.learner.pairing(w.scene), 2 if slow else max(3, min_calls // 2))
    cand = time_calls(lambda: w.learner.candidates(w.scene), 2 if slow else max(3, min_calls // 2))
    del w.learner
    state_mib, peak_mib = memory(w)
    return {"actions": a, "objects": o, "attributes": m, "V": a * (2**m - 1), "build_s": build_s,
            "cold_ms": 1e3 * median(cold), "cold_calls": len(cold), "warm_ms": 1e3 * median(warm),
            "warm_min_ms": 1e3 * min(warm), "warm_calls": len(warm), "pairing_ms": 1e3 * median(pair),
            "candidates_ms": 1e3 * median(cand), "state_mib": state_mib, "peak_mib": peak_mib}


def exponent(xs: list[float], ts: list[float], log_x: bool) -> float:
    if len(xs) < 2:
        return float("nan")
    x = np.log2(np.asarray(xs, dtype=float)) if log_x else np.asarray(xs, dtype=float)
    return float(np.polyfit(x, np.log2(np.asarray(ts, dtype=float)), 1)[0])


def stop_reason(out: list[dict], nxt: int | None, cap_s: float, max_gib: float) -> str | None:
    """Why the attribute sweep stops before ``nxt`` (None: go on)."""
    last = out[-1]
    if last["cold_ms"] / 1e3 > cap_s or last["build_s"] > cap_s:
        return f"the point at {last['attributes']} attributes took over {cap_s:g} s"
    if nxt is None or len(out) < 2:
        return None
    prev = out[-2]
    steps = (nxt - last["attributes"]) / (last["attributes"] - prev["attributes"])
    grow_t = (last["cold_ms"] / prev["cold_ms"]) ** steps
    grow_b = (last["build_s"] / prev["build_s"]) ** steps
    grow_m = 2.0 ** (nxt - last["attributes"])  # |V_i| doubles with every attribute
    t_next = max(last["cold_ms"] / 1e3 * grow_t, last["build_s"] * grow_b)
    mem_next = (last["state_mib"] + last["peak_mib"]) * grow_m / 1024
    if t_next > cap_s:
        return f"{nxt} attributes predicted to take {t_next:.0f} s (> {cap_s:g} s)"
    if mem_next > max_gib:
        return f"{nxt} attributes predicted to need {mem_next:.1f} GiB (> {max_gib:g} GiB)"
    return None


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true",
                    help=f"the small anchor only, attributes up to {QUICK_MAX_ATTRIBUTES}, shorter timing")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--cap", type=float, default=60.0, help="seconds a point may take (default 60)")
    ap.add_argument("--max-gib", type=float, default=12.0, help="memory a point may need (default 12 GiB)")
    ap.add_argument("--max-attributes", type=int, default=None, help="largest m of the attribute sweep")
    ap.add_argument("--sweeps", default=",".join(SWEEPS), help="which sweeps to run (default: all)")
    ap.add_argument("--json", metavar="FILE", help="write every figure as JSON")
    args = ap.parse_args(argv)
    info = machine()
    print_machine(info)
    budget = 0.3 if args.quick else 1.5
    min_calls = 5 if args.quick else 15
    cold_calls = 3 if args.quick else 7
    max_m = args.max_attributes or (QUICK_MAX_ATTRIBUTES if args.quick else SWEEPS["attributes"][-1])
    anchors = {"small": ANCHORS["small"]} if args.quick else ANCHORS
    results: dict[str, dict[str, list[dict]]] = {}
    fits: dict[str, dict[str, float]] = {}
    stops: dict[str, str] = {}
    for name, (a0, o0, m0) in anchors.items():
        results[name], fits[name] = {}, {}
        for var, all_values in SWEEPS.items():
            if var not in args.sweeps.split(","):
                continue
            values = [v for v in all_values if var != "attributes" or v <= max_m]
            rows, out = [], []
            for j, v in enumerate(values):
                a, o, m = {"attributes": (a0, o0, v), "objects": (a0, v, m0), "actions": (v, o0, m0)}[var]
                out.append(measure(a, o, m, args.seed, budget, min_calls, cold_calls))
                r = out[-1]
                print(f"  {name} {var}={v}: cold {r['cold_ms']:.3g} ms, warm {r['warm_ms']:.3g} ms, "
                      f"peak {r['peak_mib']:.1f} MiB, state {r['state_mib']:.1f} MiB", flush=True)
                if var == "attributes":
                    why = stop_reason(out, values[j + 1] if j + 1 < len(values) else None, args.cap, args.max_gib)
                    if why:
                        stops[name] = f"stopped after {v} attributes: {why}"
                        break
            else:
                if var == "attributes":
                    limit = "altl's limit" if values[-1] == MAX_ATTRIBUTES else f"--max-attributes {max_m}"
                    stops[name] = f"ran to {values[-1]} attributes ({limit}) within the cap"
            for k, r in enumerate(out):
                growth = r["cold_ms"] / out[k - 1]["cold_ms"] if k else float("nan")
                rows.append([r[var], str((r["actions"], r["objects"], r["attributes"])), r["V"], r["cold_ms"],
                             r["warm_ms"], r["cold_ms"] / r["warm_ms"], r["pairing_ms"], r["candidates_ms"],
                             r["peak_mib"], r["state_mib"], growth])
            xs = [r[var] for r in out]
            for kind in ("cold", "warm"):
                ts = [r[f"{kind}_ms"] for r in out]
                fits[name][f"{var}_{kind}"] = exponent(xs, ts, log_x=var != "attributes")
                fits[name][f"{var}_{kind}_last3"] = exponent(xs[-3:], ts[-3:], log_x=var != "attributes")
            results[name][var] = out
            unit = "log2(time) per attribute" if var == "attributes" else f"time ∝ {var}^k, k"
            f = fits[name]
            print_table(
                [var, "actions, objects, attributes", "Σ|V_i|", "cold ms", "warm ms", "cold / warm",
                 "warm pairing ms", "warm candidates ms", "cold peak MiB", "state MiB", "cold × previous"],
                rows, f"selection vs {var}, around ({a0}, {o0}, {m0}); fitted {unit}: cold {f[var + '_cold']:.2f} "
                f"(last three {f[var + '_cold_last3']:.2f}), warm {f[var + '_warm']:.2f} "
                f"(last three {f[var + '_warm_last3']:.2f})" + (f"; {stops[name]}" if var == "attributes" else ""),
            )
    info["loadavg_at_end"] = [round(x, 2) for x in os.getloadavg()]
    maxrss_mib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"\nload average at the end: {info['loadavg_at_end']}; peak resident size of the process "
          f"(ru_maxrss): {maxrss_mib:,.0f} MiB")
    write_json(args.json, {"benchmark": "scaling", "quick": args.quick, "machine": info, "results": results,
                           "fits": fits, "stops": stops, "cap_s": args.cap, "max_gib": args.max_gib,
                           "maxrss_mib": maxrss_mib})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
