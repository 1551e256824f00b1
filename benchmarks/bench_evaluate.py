"""``altl evaluate`` throughput with physics, 1 and 2 workers, and where the time goes (issue point (b)).

Runs ``altl.evaluation.runner.make_specs`` + ``run_trials`` on the bundled tasks with random scenes (the paper
strategy, no noise, one demonstration), as ``altl evaluate --scene random --trials N`` does, and reports:

- trials per second with 1 and with 2 workers (wall clock of ``run_trials``, process start-up included),
  the median of several rounds, since other processes may share the cores;
- the share of session time spent in physics (``physics_seconds / seconds``, summed over runs) and in
  everything else ("learning": pairing, candidates, updates, location queries, the oracle's answers);
- the mean learning time of one iteration beside the mean physics time of one execution of the task
  on the table (a demonstration counts as an execution: it places one object per action too);
- per task, the teacher's criteria answers (label + feature) beside the information bound
  ``bound_bits = Σ log2 |V_i|`` when the first criteria question is asked.

    python benchmarks/bench_evaluate.py [--quick] [--trials N] [--rounds R] [--json FILE]
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import machine, median, print_machine, print_table, write_json  # noqa: E402

from altl.evaluation.runner import make_specs, run_trials  # noqa: E402
from altl.files.taskfile import bundled_task_paths  # noqa: E402


def _children_cpu() -> float:
    """CPU seconds used by finished child processes (the pool's workers, once it has shut down)."""
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def timing(runs: list[dict]) -> dict:
    """Physics versus learning, from the runs' own clocks."""
    seconds = sum(r["seconds"] for r in runs)
    physics = sum(r["physics_seconds"] for r in runs)
    iterations = sum(len(r["trace"]) for r in runs)  # each entry is one Session._iterate
    # every table execution: the learner's executions plus every demonstration (given or asked)
    executions = sum(r["executions"] + r["demos"] + r["queries"]["demo"] for r in runs)
    placements = sum((r["executions"] + r["demos"] + r["queries"]["demo"]) * len(r["learned"]) for r in runs)
    learning = seconds - physics
    return {
        "runs": len(runs),
        "session_seconds": seconds,
        "physics_seconds": physics,
        "learning_seconds": learning,
        "physics_share": physics / seconds,
        "learning_share": learning / seconds,
        "iterations": iterations,
        "table_executions": executions,
        "learning_ms_per_iteration": 1e3 * learning / iterations,
        "physics_ms_per_execution": 1e3 * physics / executions,
        "physics_ms_per_placement": 1e3 * physics / placements,
    }


def efficiency(runs: list[dict]) -> dict:
    answers = np.array([r["queries"]["label"] + r["queries"]["feature"] for r in runs], dtype=float)
    bounds = np.array([r["bound_bits"] for r in runs if r["bound_bits"] is not None], dtype=float)
    eff = np.array([r["efficiency"] for r in runs if r["efficiency"] is not None], dtype=float)
    return {
        "runs": len(runs),
        "correct": sum(r["correct"] for r in runs) / len(runs),
        "converged": sum(r["converged"] for r in runs) / len(runs),
        "criteria_answers_mean": float(answers.mean()),
        "label_mean": float(np.mean([r["queries"]["label"] for r in runs])),
        "feature_mean": float(np.mean([r["queries"]["feature"] for r in runs])),
        "demo_queries_mean": float(np.mean([r["queries"]["demo"] for r in runs])),
        "executions_mean": float(np.mean([r["executions"] for r in runs])),
        "bound_bits_mean": float(bounds.mean()) if bounds.size else None,
        "bound_over_answers": float(bounds.mean() / answers.mean()) if bounds.size and answers.mean() else None,
        "efficiency_mean": float(eff.mean()) if eff.size else None,
        "seconds_mean": float(np.mean([r["seconds"] for r in runs])),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="20 trials per task, 2 rounds")
    ap.add_argument("--trials", type=int, help="trials per task (default 100, quick 20)")
    ap.add_argument("--rounds", type=int, help="timed rounds per worker count (default 3, quick 2)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", metavar="FILE", help="write every figure as JSON")
    args = ap.parse_args(argv)
    trials = args.trials or (20 if args.quick else 100)
    rounds = args.rounds or (2 if args.quick else 3)
    info = machine()
    print_machine(info)

    paths = [str(p) for p in bundled_task_paths()]
    specs = make_specs(paths, ["paper"], [0.0], trials=trials, seed=args.seed, scene="random", demos=1)
    print(f"\n{len(specs)} trials: {len(paths)} bundled tasks x {trials}, --scene random, paper strategy, no noise")
    run_trials(specs[:2], workers=1)  # warm-up: load the task files, import pymunk

    startup: list[float] = []
    throughput: dict[int, list[float]] = {1: [], 2: []}
    per_cpu: dict[int, list[float]] = {1: [], 2: []}  # trials per CPU second actually received
    runs_by_workers: dict[int, list[list[dict]]] = {1: [], 2: []}
    for r in range(rounds):
        t = time.perf_counter()
        run_trials(specs[:2], workers=2)  # two short trials: mostly the cost of starting the pool
        startup.append(time.perf_counter() - t)
        for workers in (1, 2):
            t, c0, k0 = time.perf_counter(), time.process_time(), _children_cpu()
            runs = run_trials(specs, workers=workers)
            wall = time.perf_counter() - t
            cpu = (time.process_time() - c0) if workers == 1 else (_children_cpu() - k0)
            throughput[workers].append(len(specs) / wall)
            per_cpu[workers].append(len(specs) / cpu)
            runs_by_workers[workers].append(runs)
            print(f"  round {r + 1}, {workers} worker(s): {wall:.2f} s, {len(specs) / wall:.1f} trials/s, "
                  f"CPU {cpu:.2f} s ({cpu / wall:.2f} cores busy), load {os.getloadavg()[0]:.2f}")

    # the same specs give the same sessions whatever the workers (checked here, cheaply)
    a, b = runs_by_workers[1][0], runs_by_workers[2][0]
    assert [(x["queries"], x["trace"][-1]["V"]) for x in a] == [(y["queries"], y["trace"][-1]["V"]) for y in b]

    t1, t2 = median(throughput[1]), median(throughput[2])
    c1, c2 = median(per_cpu[1]), median(per_cpu[2])
    print_table(
        ["workers", "rounds", "trials/s (median)", "min", "max", "speed-up", "trials per CPU second"],
        [[1, rounds, t1, min(throughput[1]), max(throughput[1]), 1.0, c1],
         [2, rounds, t2, min(throughput[2]), max(throughput[2]), t2 / t1, c2]],
        f"throughput, {len(specs)} trials per round (wall clock of run_trials, process start-up included)",
    )
    print(f"\nstarting a 2-worker pool and running 2 trials on it: {median(startup):.2f} s (median of {rounds})")

    # physics vs learning: per round with 1 worker (no contention between our own processes), median round
    per_round = [timing(runs) for runs in runs_by_workers[1]]
    per_round2 = [timing(runs) for runs in runs_by_workers[2]]
    keys = ("physics_share", "learning_ms_per_iteration", "physics_ms_per_execution", "physics_ms_per_placement")
    med = {k: statistics.median(t[k] for t in per_round) for k in keys}
    med2 = {k: statistics.median(t[k] for t in per_round2) for k in keys}
    rows = []
    for label, m in (("1", med), ("2", med2)):
        rows.append([label, 100 * m["physics_share"], 100 * (1 - m["physics_share"]), m["learning_ms_per_iteration"],
                     m["physics_ms_per_execution"], m["physics_ms_per_placement"],
                     m["physics_ms_per_execution"] / m["learning_ms_per_iteration"]])
    print_table(
        ["workers", "physics %", "learning %", "learning ms / iteration", "physics ms / execution",
         "physics ms / placement", "execution / iteration"],
        rows, "where the session time goes (the sessions' own clocks; median over rounds)",
    )
    by_task = {}
    for path in paths:
        task_runs_rounds = [[r for r in runs if r["task_file"] == path] for runs in runs_by_workers[1]]
        tt = [timing(rs) for rs in task_runs_rounds]
        by_task[path] = {k: statistics.median(t[k] for t in tt) for k in keys}
    print_table(
        ["task", "physics %", "learning ms / iteration", "physics ms / execution", "physics ms / placement"],
        [[Path(p).stem, 100 * v["physics_share"], v["learning_ms_per_iteration"], v["physics_ms_per_execution"],
          v["physics_ms_per_placement"]] for p, v in by_task.items()],
        "per task (1 worker)",
    )

    eff = {}
    for path in paths:
        eff[path] = efficiency([r for r in runs_by_workers[1][0] if r["task_file"] == path])
    print_table(
        ["task", "runs", "correct", "label", "feature", "criteria answers", "bound_bits Σlog2|V_i|",
         "bound / answers", "mean efficiency", "demo queries", "executions"],
        [[Path(p).stem, e["runs"], e["correct"], e["label_mean"], e["feature_mean"], e["criteria_answers_mean"],
          e["bound_bits_mean"], e["bound_over_answers"], e["efficiency_mean"], e["demo_queries_mean"],
          e["executions_mean"]] for p, e in eff.items()],
        "teacher answers against the information bound (means per trial)",
    )
    info["loadavg_at_end"] = [round(x, 2) for x in os.getloadavg()]
    print(f"\nload average at the end: {info['loadavg_at_end']}")
    write_json(args.json, {
        "benchmark": "evaluate", "quick": args.quick, "machine": info, "trials_per_task": trials,
        "trials": len(specs), "rounds": rounds,
        "throughput": {str(k): v for k, v in throughput.items()},
        "throughput_median": {"1": t1, "2": t2},
        "trials_per_cpu_second": {str(k): v for k, v in per_cpu.items()}, "pool_startup_seconds": startup,
        "timing_rounds": {"1": per_round, "2": per_round2}, "timing_median": {"1": med, "2": med2},
        "timing_by_task": by_task, "efficiency": eff,
    })
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
