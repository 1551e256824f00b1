"""``altl evaluate`` throughput with physics, 1 and 2 workers, and where the time goes.

Runs ``altl.evaluation.runner.make_specs`` + ``run_trials`` on the bundled tasks with random scenes (the paper
strategy, no noise, one demonstration), as ``altl evaluate --scene random --trials N`` does, and reports:

- trials per second and CPU seconds per trial with 1 and with 2 workers, both measured the same way:
  a whole ``altl evaluate`` process (the ``altl`` script beside this Python), its wall clock and the CPU time of it and
  its workers (``resource.getrusage(RUSAGE_CHILDREN)``), process start-up, imports and pool included;
  the median of several rounds, alternating the worker counts, since other processes may share the cores;
- a 1-trial ``altl evaluate`` (what one run costs beyond its sessions: start-up and imports);
- from the runs of 1 worker in this process: the share of session time spent in physics
  (``physics_seconds / seconds``, summed over runs) and in
  everything outside physics (the learner's pairing, candidates and updates, the location-query search,
  the oracle's answers, the loop's events and the run JSON: not the learner alone, so it is labelled
  "outside physics", not "learning");
- the mean time outside physics of one iteration beside the mean physics time of one execution of the
  task on the table (a demonstration counts as an execution: it places one object per action too);
- per task, the teacher's criteria answers (label + feature) beside the information bound
  ``bound_bits = Σ log2 |V_i|`` over what the demonstrations before the last criteria answer leave.

    python benchmarks/bench_evaluate.py [--quick] [--trials N] [--rounds R] [--json FILE]
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import median, print_table, run_arguments, write_json  # noqa: E402

from altl.evaluation.runner import make_specs, run_trials  # noqa: E402
from altl.files.taskfile import bundled_task_paths  # noqa: E402


def _children_cpu() -> float:
    """CPU seconds used by finished child processes and the children they waited for (the workers)."""
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def _adopt_orphans() -> None:
    """Become the subreaper of every process started below this one (Linux): a spawned worker (or the
    resource tracker) that outlives ``altl evaluate`` by a moment is then ours to wait for, and its CPU
    time is counted in ``RUSAGE_CHILDREN``."""
    import ctypes

    pr_set_child_subreaper = 36
    if ctypes.CDLL(None, use_errno=True).prctl(pr_set_child_subreaper, 1, 0, 0, 0) != 0:
        raise OSError(ctypes.get_errno(), "prctl(PR_SET_CHILD_SUBREAPER) failed")


def _reap_all(timeout_s: float = 30.0) -> None:
    """Wait for every descendant left (those that exit once ``altl evaluate`` has)."""
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        try:
            pid, _ = os.waitpid(-1, os.WNOHANG)
        except ChildProcessError:
            return
        if pid == 0:
            time.sleep(0.01)
    raise RuntimeError("a process started by altl evaluate did not exit")


def evaluate_process(trials: int, workers: int, seed: int) -> dict[str, float]:
    """Run ``altl evaluate --trials T --scene random --workers W`` on every bundled task as a new process
    (the runs written as JSON to a temporary file); its wall clock, and the CPU time of it and of every
    process under it (its spawned workers), once all have exited."""
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [str(Path(sys.executable).with_name("altl")), "evaluate", "--trials", str(trials), "--scene", "random",
               "--seed", str(seed), "--workers", str(workers), "--json", str(Path(tmp) / "runs.json")]
        t, c0 = time.perf_counter(), _children_cpu()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        wall = time.perf_counter() - t
        _reap_all()
        return {"wall_s": wall, "cpu_s": _children_cpu() - c0}


def timing(runs: list[dict]) -> dict:
    """Physics versus everything outside it, from the runs' own clocks (the JSON keys say "learning")."""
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
    ap.add_argument("--max-workers", type=int, default=2, help="largest worker count timed (default 2)")
    args, trials, rounds, info = run_arguments(ap, argv, trials=100, quick_trials=20)

    paths = [str(p) for p in bundled_task_paths()]
    specs = make_specs(paths, ["paper"], [0.0], trials=trials, seed=args.seed, scene="random", demos=1)
    print(f"\n{len(specs)} trials: {len(paths)} bundled tasks x {trials}, --scene random, paper strategy, no noise")
    run_trials(specs[:2], workers=1)  # warm-up: load the task files, import pymunk
    _adopt_orphans()

    counts = list(range(1, args.max_workers + 1))
    procs: dict[int, list[dict[str, float]]] = {w: [] for w in counts}
    single: list[dict[str, float]] = []
    runs_by_workers: dict[int, list[list[dict]]] = {1: []}
    for r in range(rounds):
        single.append(evaluate_process(1, 1, args.seed))  # one trial of each task: mostly start-up
        for workers in counts:
            procs[workers].append(evaluate_process(trials, workers, args.seed))
            p = procs[workers][-1]
            print(f"  round {r + 1}, {workers} worker(s): {p['wall_s']:.2f} s, {len(specs) / p['wall_s']:.1f} "
                  f"trials/s, CPU {p['cpu_s']:.2f} s ({p['cpu_s'] / p['wall_s']:.2f} cores busy), "
                  f"load {os.getloadavg()[0]:.2f}")
        runs_by_workers[1].append(run_trials(specs, workers=1))  # in this process: the sessions' clocks

    # the same specs give the same sessions whatever the workers (checked here, cheaply)
    a, b = runs_by_workers[1][0], run_trials(specs[:20], workers=2)
    assert [(x["queries"], x["trace"][-1]["V"]) for x in a[:20]] == [(y["queries"], y["trace"][-1]["V"]) for y in b]

    n = len(specs)
    rate = {w: median([n / p["wall_s"] for p in procs[w]]) for w in counts}
    cpu_per_trial = {w: median([p["cpu_s"] / n for p in procs[w]]) for w in counts}
    print_table(
        ["workers", "rounds", "trials/s (median)", "min", "max", "speed-up", "CPU ms per trial",
         "CPU per trial / 1 worker's"],
        [[w, rounds, rate[w], min(n / p["wall_s"] for p in procs[w]), max(n / p["wall_s"] for p in procs[w]),
          rate[w] / rate[1], 1e3 * cpu_per_trial[w], cpu_per_trial[w] / cpu_per_trial[1]] for w in counts],
        f"whole `altl evaluate` processes, {n} trials each (wall clock; CPU of the process and its workers; "
        "start-up, imports and the pool included)",
    )
    one = {k: median([p[k] for p in single]) for k in ("wall_s", "cpu_s")}
    print(f"\na 1-trial `altl evaluate` of the {len(paths)} bundled tasks ({len(paths)} sessions): "
          f"{one['wall_s']:.2f} s wall, {one['cpu_s']:.2f} s CPU (median of {rounds})")

    # physics vs learning: per round with 1 worker (no contention between our own processes), median round
    per_round = [timing(runs) for runs in runs_by_workers[1]]
    keys = ("physics_share", "learning_ms_per_iteration", "physics_ms_per_execution", "physics_ms_per_placement")
    med = {k: statistics.median(t[k] for t in per_round) for k in keys}
    rows = []
    for label, m in (("1", med),):
        rows.append([label, 100 * m["physics_share"], 100 * (1 - m["physics_share"]), m["learning_ms_per_iteration"],
                     m["physics_ms_per_execution"], m["physics_ms_per_placement"],
                     m["physics_ms_per_execution"] / m["learning_ms_per_iteration"]])
    print_table(
        ["workers", "physics %", "outside physics %", "outside physics ms / iteration",
         "physics ms / execution (demos too)", "physics ms / placement", "execution / iteration"],
        rows, "where the session time goes (the sessions' own clocks; median over rounds)",
    )
    by_task = {}
    for path in paths:
        task_runs_rounds = [[r for r in runs if r["task_file"] == path] for runs in runs_by_workers[1]]
        tt = [timing(rs) for rs in task_runs_rounds]
        by_task[path] = {k: statistics.median(t[k] for t in tt) for k in keys}
    print_table(
        ["task", "physics %", "outside physics ms / iteration", "physics ms / execution (demos too)",
         "physics ms / placement"],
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
        "processes": {str(k): v for k, v in procs.items()}, "trials_per_second_median": rate,
        "cpu_seconds_per_trial_median": cpu_per_trial, "one_trial_evaluate": single,
        "timing_rounds": {"1": per_round}, "timing_median": {"1": med},
        "timing_by_task": by_task, "efficiency": eff,
    })
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
