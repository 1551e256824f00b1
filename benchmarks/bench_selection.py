"""Query-selection latency of altl beside a naive reference, in the same run.

One selection is what one iteration of the learner does to choose a query (``Session._iterate``):
``Learner.pairing(scene)`` (the confidence), ``Learner.candidates(scene)`` (every label and feature
query with its information gain) and the paper strategy's choice among them.

The naive reference is written here, not in altl: every hypothesis is a Python dict
``{attribute: value}``, v+(o) and j(f) are counted by looping over the dicts, and the pairing is found
by scipy's ``linear_sum_assignment`` (the Hungarian method): the obvious implementation a researcher
would write. It is always run in full and timed as it runs (nothing is sampled or extrapolated); at
(16, 32, 16), where its version spaces are a million dicts, it runs only with ``--naive-large``. Where
it runs, it must agree with altl on the version spaces, the votes, the counts, the candidate gains,
the best gain, the number of ties and the pairing's total (asserted).

    python benchmarks/bench_selection.py [--quick] [--json FILE] [--profile]
"""

from __future__ import annotations

import argparse
import cProfile
import io
import math
import os
import pstats
import sys
import time
from itertools import combinations
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import (  # noqa: E402
    World,
    machine,
    make_world,
    median,
    pct,
    print_machine,
    print_table,
    select,
    time_calls,
    write_json,
)

from altl.core.options import Options  # noqa: E402
from altl.learning.learner import Learner  # noqa: E402
from altl.learning.queries import GAIN_TIE_TOLERANCE  # noqa: E402
from altl.learning.strategies import get_strategy  # noqa: E402

TARGETS_MS = {(8, 12, 8): 5.0, (16, 32, 16): 100.0}
SIZES = [(4, 6, 4), (6, 9, 6), (8, 12, 8), (16, 32, 16)]  # (actions, objects, attributes)


# -- the naive reference ------------------------------------------------------------------------
def naive_after_demo(obj_codes: tuple[int, ...]) -> list[dict[int, int]]:
    """Every hypothesis consistent with one positive example: each non-empty set of its attribute
    values, as a dict (the empty conjunction excluded, as altl's default)."""
    m = len(obj_codes)
    return [{a: obj_codes[a] for a in combo} for r in range(1, m + 1) for combo in combinations(range(m), r)]


def naive_accepts(h: dict[int, int], obj: dict[int, int]) -> bool:
    for a, v in h.items():  # noqa: SIM110 - an explicit loop is the naive reference's fastest form
        if obj[a] != v:
            return False
    return True


def naive_apply(hyps: list[dict[int, int]], evidence) -> list[dict[int, int]]:
    """One answer, by filtering the list of dicts."""
    if evidence.attribute is not None:
        return [h for h in hyps if (evidence.attribute in h) == evidence.answer]
    obj = dict(enumerate(evidence.obj.codes))
    return [h for h in hyps if naive_accepts(h, obj) == evidence.answer]


def naive_spaces_from_evidence(world: World) -> list[list[dict[int, int]]]:
    """The naive version spaces built from scratch from the world's evidence."""
    spaces: list[list[dict[int, int]] | None] = [None] * world.task.n_actions
    for i, e in world.evidence:
        if spaces[i] is None:
            assert e.cause == "demonstration" and e.answer
            spaces[i] = naive_after_demo(e.obj.codes)
        else:
            spaces[i] = naive_apply(spaces[i], e)
    return spaces


def naive_spaces(world: World) -> tuple[list, list[int]]:
    """Every action's hypotheses, as dicts (converted from altl's masks: the state the naive selection
    starts from, not timed), and their numbers."""
    out = []
    for space in world.learner.spaces:
        masks = space.masks
        out.append([{a: space.anchor[a] for a in range(space.m) if int(h) >> a & 1} for h in masks])
    return out, [v.size for v in world.learner.spaces]


def _h(p: float) -> float:
    if p <= 0.0 or p >= 1.0:
        return 0.0
    return -(p * math.log2(p) + (1 - p) * math.log2(1 - p))


def naive_votes(hyps: list[dict[int, int]], scene: list[dict[int, int]], m: int) -> tuple[list[int], list[int]]:
    """v+(o) for each scene object and j(f) for each attribute, by looping over the dicts."""
    votes = [0] * len(scene)
    counts = [0] * m
    for h in hyps:
        for k, o in enumerate(scene):
            if naive_accepts(h, o):
                votes[k] += 1
        for a in h:
            counts[a] += 1
    return votes, counts


def naive_pairing(probs: list[list[float]]) -> float:
    """The best total positive-vote probability over one-to-one pairings (the Hungarian method)."""
    from scipy.optimize import linear_sum_assignment  # imported before timing (see main)

    m = np.array(probs, dtype=float)
    rows, cols = linear_sum_assignment(m, maximize=True)
    return float(m[rows, cols].sum())


def naive_candidates(votes_by_action, counts_by_action, sizes, scene, ids, anchors):
    """Label and feature candidates with positive gain, as altl forms them: (kind, action, key, gain, object)."""
    out = []
    for i, (votes, counts, size) in enumerate(zip(votes_by_action, counts_by_action, sizes, strict=True)):
        if size <= 1:
            continue
        for k, v in enumerate(votes):
            g = _h(v / size)
            if g > 0:
                out.append(("label", i, ids[k], g, ids[k]))
        for a, j in enumerate(counts):
            g = _h(j / size)
            if g > 0:
                carriers = [k for k, o in enumerate(scene) if o[a] == anchors[i][a]]
                carriers.sort(key=lambda k, votes=votes: (-votes[k], ids[k]))
                out.append(("feature", i, a, g, ids[carriers[0]] if carriers else None))
    return out


def naive_choose(cands, rng: np.random.Generator):
    if not cands:
        return None, 0
    top = max(c[3] for c in cands)
    best = [c for c in cands if c[3] >= top - GAIN_TIE_TOLERANCE]
    k = int(rng.integers(len(best))) if len(best) > 1 else 0
    return best[k], len(best)


def naive_select(spaces, sizes, scene_objs, m: int, rng):
    """The naive selection, in full. Returns its result and the seconds spent in (votes+candidates, pairing)."""
    scene = [dict(enumerate(o.codes)) for o in scene_objs]
    ids = [o.id for o in scene_objs]
    t = time.perf_counter()
    votes_by_action, counts_by_action, vote_seconds = [], [], 0.0
    for hyps, _size in zip(spaces, sizes, strict=True):
        t1 = time.perf_counter()
        votes, counts = naive_votes(hyps, scene, m)
        vote_seconds += time.perf_counter() - t1
        votes_by_action.append(votes)
        counts_by_action.append(counts)
    anchors = []  # the value each constrained attribute takes (the same in every hypothesis)
    for hyps in spaces:
        anchor: dict[int, int] = {}
        for h in hyps:
            anchor.update(h)
        anchors.append([anchor.get(a) for a in range(m)])
    probs = [[v / size for v in votes] for votes, size in zip(votes_by_action, sizes, strict=True)]
    t1 = time.perf_counter()
    cands = naive_candidates(votes_by_action, counts_by_action, sizes, scene, ids, anchors)
    choice = naive_choose(cands, rng)
    rest_seconds = time.perf_counter() - t1
    t1 = time.perf_counter()
    total = naive_pairing(probs) if len(scene) >= len(spaces) else sum(max(row) for row in probs)
    pair_seconds = time.perf_counter() - t1
    measured = time.perf_counter() - t
    return {
        "votes": votes_by_action,
        "counts": counts_by_action,
        "candidates": cands,
        "choice": choice,
        "pairing_total": total,
        "seconds": vote_seconds + rest_seconds + pair_seconds,
        "seconds_votes": vote_seconds + rest_seconds,
        "seconds_pairing": pair_seconds,
        "seconds_measured": measured,
    }


# -- the agreement check --------------------------------------------------------------------------
def check_agreement(world: World) -> dict:
    """Run the naive reference in full (its own version spaces) and assert that it agrees with altl
    on the votes, counts, candidate gains, best gain, ties and the pairing total."""
    m = world.task.domain.n_attributes
    spaces = naive_spaces_from_evidence(world)
    for hyps, space in zip(spaces, world.learner.spaces, strict=True):
        assert len(hyps) == space.size, (len(hyps), space.size)
        naive_set = {tuple(sorted(h.items())) for h in hyps}
        altl_set = {c.terms for c in space.hypotheses()}
        assert naive_set == altl_set, "naive and altl version spaces differ"
    sizes = [len(h) for h in spaces]
    naive = naive_select(spaces, sizes, world.scene, m, np.random.default_rng(0))
    learner = world.learner
    for i, space in enumerate(learner.spaces):
        assert naive["votes"][i] == space.positive_votes(world.scene).tolist(), f"v+ differ, action {i}"
        assert naive["counts"][i] == space.feature_counts().tolist(), f"j(f) differ, action {i}"
    cands = learner.candidates(world.scene)
    altl_c = sorted((c.kind, c.action, c.object_id if c.kind == "label" else c.attribute, c.object_id, c.gain)
                    for c in cands)
    naive_c = sorted((k, i, key, obj, g) for k, i, key, g, obj in naive["candidates"])
    assert len(altl_c) == len(naive_c), (len(altl_c), len(naive_c))
    for a, b in zip(altl_c, naive_c, strict=True):
        assert a[:4] == b[:4], (a, b)
        assert abs(a[4] - b[4]) < 1e-12, (a, b)
    choice = get_strategy("paper").choose(cands, np.random.default_rng(0))
    (best, n_best) = naive["choice"]
    assert abs(choice[0].candidate.gain - best[3]) < 1e-12 and choice[0].n_best == n_best
    pairing = learner.pairing(world.scene)
    assert abs(sum(pairing.probabilities) - naive["pairing_total"]) < 1e-9, (pairing, naive["pairing_total"])
    return {"candidates": len(cands), "best_gain": best[3], "n_best": n_best,
            "pairing_total": naive["pairing_total"]}


# -- the benchmark --------------------------------------------------------------------------------
def bench_altl(world: World, repeats: int, min_seconds: float) -> dict:
    strategy = get_strategy("paper")
    rng = np.random.default_rng(0)
    times = time_calls(lambda: select(world.learner, world.scene, strategy, rng), repeats, min_seconds)

    def cold():
        # Every version space as if new: nothing cached (the worst case, right after demonstrations).
        for space in world.learner.spaces:
            space._cache.clear()
        select(world.learner, world.scene, strategy, rng)

    cold_times = time_calls(cold, max(5, repeats // 4))
    parts = {}
    parts["pairing"] = median(time_calls(lambda: world.learner.pairing(world.scene), max(3, repeats // 4)))
    parts["candidates"] = median(time_calls(lambda: world.learner.candidates(world.scene), max(3, repeats // 4)))
    return {"median_s": median(times), "cold_median_s": median(cold_times),
            "min_s": min(times), "p10_s": pct(times, 10), "p90_s": pct(times, 90),
            "calls": len(times),
            "pairing_s": parts["pairing"], "candidates_s": parts["candidates"]}


NOISY_OPTIONS = {"teacher_error": 0.1, "criteria_prior": "sparse"}


def with_noise_model(world: World, options: dict[str, object]) -> World:
    """The world's evidence fed to a learner with other ``options`` (e.g. assuming a noisy teacher)."""
    learner = Learner.start(world.task, Options().with_overrides(options))
    for i, e in world.evidence:
        learner, _ = learner.observe(i, e)
    return World(world.task, world.scene, learner, list(world.evidence), world.answers)


def bench_naive(world: World, repeats: int) -> dict:
    """The naive selection on the world's state, every hypothesis a dict; the median of ``repeats`` runs."""
    m = world.task.domain.n_attributes
    rng = np.random.default_rng(1)
    spaces, sizes = naive_spaces(world)
    runs = [naive_select(spaces, sizes, world.scene, m, rng) for _ in range(repeats)]
    pick = sorted(runs, key=lambda r: r["seconds"])[len(runs) // 2]
    return {k: pick[k] for k in ("seconds", "seconds_votes", "seconds_pairing", "seconds_measured")} | {
        "hypotheses": sum(sizes), "repeats": repeats}


def converge(n_actions: int, n_objects: int, m: int, seed: int) -> dict:
    """Answers the paper strategy needs to reach the ground truth (no physics, no noise), against
    Σ log2 |V_i| after the demonstration."""
    world = make_world(n_actions, n_objects, m, seed, answers=10_000)
    bound = float(sum(np.log2(2**m - 1) for _ in range(n_actions)))
    correct = all(world.learner.learned_criteria(i) == a.criteria for i, a in enumerate(world.task.actions))
    return {"answers": world.answers, "bound_bits": bound, "converged": world.learner.converged,
            "correct": correct}


def profile_selection(world: World, calls: int, top: int = 15) -> str:
    strategy = get_strategy("paper")
    rng = np.random.default_rng(0)
    prof = cProfile.Profile()
    prof.enable()
    for _ in range(calls):
        select(world.learner, world.scene, strategy, rng)
    prof.disable()
    out = io.StringIO()
    stats = pstats.Stats(prof, stream=out).strip_dirs()
    out.write(f"{calls} selections, sorted by internal time:\n")
    stats.sort_stats("tottime").print_stats(top)
    out.write("sorted by cumulative time:\n")
    stats.sort_stats("cumtime").print_stats(top)
    return out.getvalue()


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="fewer repeats and smaller naive samples")
    ap.add_argument("--json", metavar="FILE", help="write every figure as JSON")
    ap.add_argument("--profile", action="store_true", help="cProfile the selection at (16, 32, 16)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--naive-large", action="store_true",
                    help="run the naive reference at (16, 32, 16) too (a million dict hypotheses: minutes, GBs)")
    args = ap.parse_args(argv)
    from scipy.optimize import linear_sum_assignment  # noqa: F401  (the naive pairing's import, not timed)

    quick = args.quick
    info = machine()
    print_machine(info)

    # 1. agreement on small sizes (naive in full, its own version spaces, every permutation)
    checks = []
    for (a, o, m) in SIZES[:3]:
        for answers in (0, 2 * a):
            w = make_world(a, o, m, args.seed, answers)
            checks.append({"size": [a, o, m], "answers": w.answers, **check_agreement(w)})
    print_table(
        ["actions, objects, attributes", "answers", "candidates", "best gain", "ties", "pairing total",
         ],
        [[str(tuple(c["size"])), c["answers"], c["candidates"], c["best_gain"], c["n_best"],
          c["pairing_total"]] for c in checks],
        "naive reference == altl (asserted: version spaces, votes, counts, candidate gains, best gain, ties, "
        "pairing total)",
    )

    # 2. latency, altl beside naive, in the same run
    repeats = 20 if quick else 100
    min_seconds = 0.5 if quick else 3.0
    naive_repeats = 1 if quick else 3
    rows, naive_rows, noisy_rows, results = [], [], [], []
    for (a, o, m) in SIZES:
        for answers in (0, 2 * a):
            w = make_world(a, o, m, args.seed, answers)
            r_altl = bench_altl(w, repeats if m < 16 else max(10, repeats // 5), min_seconds)
            r_noisy = bench_altl(with_noise_model(w, NOISY_OPTIONS), repeats if m < 16 else max(10, repeats // 5),
                                 min_seconds)
            r_naive = bench_naive(w, naive_repeats) if m < 16 or args.naive_large else None
            target = TARGETS_MS.get((a, o, m)) if answers == 0 else None
            med_ms = r_altl["median_s"] * 1e3
            cold_ms = r_altl["cold_median_s"] * 1e3
            noisy_rows.append([str((a, o, m)), w.answers, r_altl["cold_median_s"] * 1e3, r_noisy["cold_median_s"] * 1e3,
                               r_altl["median_s"] * 1e3, r_noisy["median_s"] * 1e3,
                               r_noisy["median_s"] / r_altl["median_s"]])
            res = {"size": [a, o, m], "answers": w.answers, "V": sum(w.sizes), "altl": r_altl, "noisy": r_noisy,
                   "naive": r_naive, "target_ms": target,
                   "target_met": None if target is None else cold_ms <= target}
            results.append(res)
            rows.append([
                str((a, o, m)), w.answers, sum(w.sizes), cold_ms, med_ms, r_altl["min_s"] * 1e3, r_altl["p90_s"] * 1e3,
                r_altl["calls"], r_altl["pairing_s"] * 1e3, r_altl["candidates_s"] * 1e3,
                f"{target:g}" + (" met" if res["target_met"] else " MISSED") if target else "",
            ])
            if r_naive is None:
                naive_rows.append([str((a, o, m)), w.answers, cold_ms, med_ms, "not run (--naive-large)", "", "",
                                   "", ""])
                continue
            # The naive version caches nothing: every selection of it is cold, so it is set beside altl cold.
            res["ratio_cold"] = r_naive["seconds"] / r_altl["cold_median_s"]
            res["ratio_warm"] = r_naive["seconds"] / r_altl["median_s"]
            naive_rows.append([
                str((a, o, m)), w.answers, cold_ms, med_ms, r_naive["seconds_votes"] * 1e3,
                r_naive["seconds_pairing"] * 1e3, r_naive["seconds"] * 1e3, res["ratio_cold"], res["ratio_warm"],
            ])
    print_table(
        ["actions, objects, attributes", "answers", "Σ|V_i|", "cold median ms", "median ms", "min ms", "p90 ms",
         "calls", "pairing ms", "candidates ms", "target ms (on cold)"],
        rows, "altl query selection (one selection = pairing + candidates + paper choice; cold: nothing cached, "
              "as right after the demonstrations; the others: an unchanged state selected again)",
    )
    print_table(
        ["actions, objects, attributes", "answers", "cold ms, ε = 0", "cold ms, ε = 0.1 sparse", "median ms, ε = 0",
         "median ms, ε = 0.1 sparse", "median ratio"],
        noisy_rows, "the same selections by a learner assuming teacher_error 0.1 with the sparse prior "
                    "(weighted votes and gains), fed the same evidence",
    )
    print_table(
        ["actions, objects, attributes", "answers", "altl cold ms", "altl warm ms", "naive votes+gains ms",
         "naive pairing ms", "naive total ms", "naive / altl cold", "naive / altl warm"],
        naive_rows, "the naive reference in the same run, measured in full (dict hypotheses, pairing by "
                    "linear_sum_assignment)",
    )

    # 3. answers to reach the ground truth against the information bound (learner loop, no physics)
    eff = []
    for (a, o, m) in SIZES:
        for s in range((1 if quick else 3) if m >= 16 else (3 if quick else 10)):
            eff.append({"size": [a, o, m], "seed": s, **converge(a, o, m, args.seed + s)})
    rows = []
    for (a, o, m) in SIZES:
        es = [e for e in eff if e["size"] == [a, o, m]]
        ans = np.array([e["answers"] for e in es], dtype=float)
        rows.append([str((a, o, m)), len(es), float(ans.mean()), float(ans.min()), float(ans.max()),
                     es[0]["bound_bits"], es[0]["bound_bits"] / ans.mean(),
                     f"{sum(e['correct'] for e in es)}/{len(es)}"])
    print_table(
        ["actions, objects, attributes", "worlds", "mean answers", "min", "max", "Σ log2|V_i| (bits)",
         "bits per answer", "correct"],
        rows, "criteria answers from one demonstration to the ground truth (paper strategy, oracle, no physics)",
    )

    prof_text = None
    if args.profile:
        w = make_world(16, 32, 16, args.seed, 0)
        prof_text = profile_selection(w, 5 if quick else 20)
        print("\ncProfile of the selection at (16, 32, 16), one demonstration per action:\n")
        print(prof_text)

    info["loadavg_at_end"] = [round(x, 2) for x in os.getloadavg()]
    print(f"\nload average at the end: {info['loadavg_at_end']}")
    write_json(args.json, {"benchmark": "selection", "quick": quick, "machine": info, "agreement": checks,
                           "latency": results, "convergence": eff, "profile": prof_text})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
