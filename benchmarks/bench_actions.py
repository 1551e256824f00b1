"""How a session's time grows with the number of actions: generated stacking tasks of 4–32 actions.

Each task stacks ``n`` tiles of the bundled blocks domain, bottom first; action k's criteria cycle
through the sandwich task's four (so every action has one or two constrained attributes), and its
expected z is where the canonical stack of those objects settles on altl's table, with the sandwich
task's z deviation (2 cm) and a 0.25 cm x deviation (the sandwich's 5 cm lets a tall stack of 12 and 8 cm
tiles topple too often for the simulated teacher to demonstrate it), and the option ``demo_rule: any``:
the ``stable`` rule predicts a landing only on a face tilted less than 1 mrad, and from the ninth tile
up a stack tilts more, so the teacher would find no point to release at. The task files are written
to a temporary folder.
For each size the benchmark times sessions on random scenes (paper strategy, no noise, one
demonstration) and, in the same run, a bare ``Space.step`` on stacks of 1…n tiles, and reports the
time per session, its floor (the needed placements × their steps × the step time on a stack of that
many tiles; see ``bench_physics.py``), the ratio, and where the rest goes (the sessions' physics
clock against the learning around it).

    python benchmarks/bench_actions.py [--quick] [--sizes 4,8,16,32] [--trials N] [--json FILE]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import machine, print_machine, print_table, write_json  # noqa: E402
from bench_physics import run_round, step_seconds  # noqa: E402

from altl.evaluation.runner import make_specs  # noqa: E402
from altl.files.bundled import bundled_tasks_dir  # noqa: E402
from altl.files.taskfile import load_task  # noqa: E402
from altl.world.stacks import settle_stack  # noqa: E402

# (criteria, an object meeting them) of the sandwich task's four actions, cycled
CYCLE = [
    ("{shape: rectangle}", "large blue rectangle"),
    ("{color: yellow, size: small}", "small yellow square"),
    ("{color: red, shape: circle}", "small red circle"),
    ("{shape: rectangle}", "small green rectangle"),
]


def task_text(n: int, z_means: list[float] | None, domain: Path) -> str:
    """The YAML of the n-action task (expected z 0 until the canonical stack has been settled)."""
    lines = [f"name: stack-{n}", f"domain: {domain}", "actions:"]
    for k in range(n):
        criteria, _ = CYCLE[k % len(CYCLE)]
        z = z_means[k] if z_means else 0.0
        lines += [f"  - label: tile {k + 1}", f"    criteria: {criteria}",
                  f"    expectations: {{mean: [0.0, {z:.2f}], std: [0.25, 2.0]}}"]
    lines += ["options: {demo_rule: any}"]  # see the module's docstring
    lines += ["demonstrations:", "  - [" + ", ".join(CYCLE[k % len(CYCLE)][1] for k in range(n)) + "]"]
    return "\n".join(lines) + "\n"


def write_task(folder: Path, n: int) -> Path:
    """Write the n-action task, its z means where its demonstration's stack settles."""
    domain = bundled_tasks_dir() / "domains" / "blocks.yaml"
    path = folder / f"stack-{n}.yaml"
    path.write_text(task_text(n, None, domain))
    task = load_task(path)
    settled = settle_stack(task.domain, [step.obj for step in task.demonstrations[0]])
    path.write_text(task_text(n, [z for _, z in settled], domain))
    return path


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="sizes 4, 8, 16; 3 trials each")
    ap.add_argument("--sizes", default=None, help="comma-separated numbers of actions (default 4,8,16,32)")
    ap.add_argument("--trials", type=int, help="sessions per size (default 4 for 32 actions, else 10; quick 3)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", metavar="FILE", help="write every figure as JSON")
    args = ap.parse_args(argv)
    sizes = [int(s) for s in (args.sizes or ("4,8,16" if args.quick else "4,8,16,32")).split(",")]
    info = machine()
    print_machine(info)
    rows, results = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for n in sizes:
            path = write_task(Path(tmp), n)
            trials = args.trials or (3 if args.quick else (4 if n >= 32 else 10))
            specs = make_specs([str(path)], ["paper"], [0.0], trials=trials, seed=args.seed, scene="random", demos=1)
            run_round(specs[:1], {1: 1e-6})  # warm-up
            floor = {k: step_seconds(k, 2000) for k in range(1, n + 1)}
            t = time.process_time()
            m = run_round(specs, floor)
            m["cpu_s_total"] = time.process_time() - t
            m.update({"actions": n, "trials": trials, "step_us_top": 1e6 * floor[n]})
            results.append(m)
            print(f"  {n} actions: {m['cpu_ms']:.0f} ms per session, floor {m['floor_ms']:.0f} ms, "
                  f"ratio {m['ratio']:.2f}")
            rows.append([n, trials, m["cpu_ms"], m["floor_ms"], m["ratio"], 100 * m["physics_share"],
                         m["needed_placements"], m["all_placements"], m["steps_per_needed"], m["step_us_top"]])
    print_table(
        ["actions", "sessions", "ms per session", "floor ms", "session / floor", "physics %", "placements needed",
         "placements made", "steps per placement", "µs per step, full stack"],
        rows, "generated n-action stacking tasks (random scenes, paper strategy, no noise; CPU time)",
    )
    write_json(args.json, {"benchmark": "actions", "machine": info, "results": results})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
