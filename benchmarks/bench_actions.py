"""How a session's time grows with the number of actions: generated stacking tasks of 4–32 actions.

Each task stacks ``n`` tiles, bottom first; action k's criteria cycle through the sandwich task's four
(so every action has one or two constrained attributes). The domain is the bundled blocks domain's
attributes with **one tile for every object, 12 × 3 cm** (``blocks-even``, written with the task files to
a temporary folder), because the bundled geometry cannot make a tall stack that the simulated teacher
can demonstrate:

* in the bundled domain a large tile is 4 cm thick and a small one 3 cm, and 24 of every 32 actions
  (the rectangles and the red circles) leave the size free. A demonstration the teacher draws itself
  (the one a session asks for when it is unsure) picks random sizes, so its stack ends up to ±5 cm
  away from the expected z means, beyond the accepted region: a tile's z is set by the tiles under
  it, so no retry at another point can help, and the teacher retried every step 40 times, each try
  taken back by replaying the stack, for 25 whole attempts before giving up (minutes per session at
  32 actions, then an error);
* a stack of 12 and 8 cm wide tiles leans: the top of a 32-tile stack settled 0.5 cm off x with a
  tilt of 0.02 rad, so even the task file's own demonstration failed in most attempts.

With one 12 × 3 cm tile every stack has the same height whatever its objects, and a 32-tile stack
leans less than 0.01 rad (1–8 rejected tries per demonstration in 8 measured). Each action's expected
z is where the canonical stack settles on altl's table, with the sandwich task's z deviation (2 cm)
and a 0.25 cm x deviation (the sandwich's 5 cm would release tiles off a tall stack), and the option
``demo_rule: any``: the ``stable`` rule predicts a landing only on a face tilted less than 1 mrad,
and a tall stack tilts more, so the teacher would find no point to release at.

For each size the benchmark times sessions on random scenes (paper strategy, no noise, one
demonstration) and, in the same run, a bare ``Space.step`` on stacks of 1…n of those tiles, and
reports the time per session, its floor (the needed placements × their steps × the step time on a
stack of that many tiles; see ``bench_physics.py``), the ratio, and where the rest goes (the sessions'
physics clock against the learning around it). Between successive sizes it reports growth exponents
(time ∝ actions^k) of the session, of the floor and of the floor's three factors.

    python benchmarks/bench_actions.py [--quick] [--sizes 4,8,16,32] [--trials N] [--json FILE]
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import machine, print_machine, print_table, write_json  # noqa: E402
from bench_physics import run_round, step_seconds  # noqa: E402

from altl.core.domain import Tile  # noqa: E402
from altl.evaluation.runner import make_specs  # noqa: E402
from altl.files.taskfile import load_task  # noqa: E402
from altl.world.stacks import settle_stack  # noqa: E402

# (criteria, an object meeting them) of the sandwich task's four actions, cycled
CYCLE = [
    ("{shape: rectangle}", "large blue rectangle"),
    ("{color: yellow, size: small}", "small yellow square"),
    ("{color: red, shape: circle}", "small red circle"),
    ("{shape: rectangle}", "small green rectangle"),
]

TILE = Tile(12.0, 3.0)
"""The one tile of every object of the generated domain (see the module's docstring)."""

DOMAIN = f"""name: blocks-even
attributes:
  color: [red, yellow, blue, green]
  size: [small, large]
  shape: [circle, triangle, rectangle, square]
tiles:
  by: size
  small: {{width: {TILE.width_cm}, thickness: {TILE.thickness_cm}}}
  large: {{width: {TILE.width_cm}, thickness: {TILE.thickness_cm}}}
table: {{surface: 21.0}}
"""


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
    """Write the domain and the n-action task, its z means where its demonstration's stack settles."""
    domain = folder / "blocks-even.yaml"
    domain.write_text(DOMAIN)
    path = folder / f"stack-{n}.yaml"
    path.write_text(task_text(n, None, domain))
    task = load_task(path)
    settled = settle_stack(task.domain, [step.obj for step in task.demonstrations[0]])
    path.write_text(task_text(n, [z for _, z in settled], domain))
    return path


def growth(results: list[dict], key: str) -> list[float]:
    """k of ``key`` ∝ actions^k between each size and the one before it (NaN for the first)."""
    out = [float("nan")]
    for a, b in zip(results, results[1:], strict=False):
        out.append(math.log(b[key] / a[key]) / math.log(b["actions"] / a["actions"]))
    return out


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
            if n < 32:
                run_round(specs[:1], {1: 1e-6})  # warm-up (at 32 one session is long enough to warm itself)
            floor = {k: step_seconds(k, 2000, TILE) for k in range(1, n + 1)}
            t = time.process_time()
            m = run_round(specs, floor)
            m["cpu_s_total"] = time.process_time() - t
            m.update({"actions": n, "trials": trials, "step_us_top": 1e6 * floor[n],
                      "step_us_mean": 1e6 * m["floor_ms"] / 1e3 / (m["needed_placements"] * m["steps_per_needed"])})
            results.append(m)
            print(f"  {n} actions: {m['cpu_ms']:.0f} ms per session, floor {m['floor_ms']:.0f} ms, "
                  f"ratio {m['ratio']:.2f}")
            rows.append([n, trials, m["cpu_ms"], m["floor_ms"], m["ratio"], 100 * m["physics_share"],
                         m["needed_placements"], m["all_placements"], m["steps_per_needed"], m["step_us_mean"],
                         m["step_us_top"]])
    print_table(
        ["actions", "sessions", "ms per session", "floor ms", "session / floor", "physics %", "placements needed",
         "placements made", "steps per placement", "µs per step, mean over the floor", "µs per step, full stack"],
        rows, "generated n-action stacking tasks (random scenes, paper strategy, no noise; CPU time; physics % is "
              "the sessions' physics clock over their wall clock)",
    )
    keys = {"session": "cpu_ms", "floor": "floor_ms", "placements needed": "needed_placements",
            "steps per placement": "steps_per_needed", "µs per step (mean)": "step_us_mean"}
    exps = {name: growth(results, key) for name, key in keys.items()}
    print_table(
        ["from → to actions", *keys],
        [[f"{a['actions']} → {b['actions']}", *[exps[name][j + 1] for name in keys]]
         for j, (a, b) in enumerate(zip(results, results[1:], strict=False))],
        "growth exponents k (time ∝ actions^k between successive sizes); floor = placements × steps × µs per step, "
        "so its k is the sum of the last three",
    )
    info["loadavg_at_end"] = [round(x, 2) for x in os.getloadavg()]
    print(f"\nload average at the end: {info['loadavg_at_end']}")
    write_json(args.json, {"benchmark": "actions", "machine": info, "tile": [TILE.width_cm, TILE.thickness_cm],
                           "results": results, "growth_exponents": exps})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
