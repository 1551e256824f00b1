"""The physics floor of a simulated session, and the session time as a multiple of it.

The floor is what the physics alone must cost: the placements a session needs (the demonstrations'
tiles and every tile an execution or a location query places; not the teacher's discarded tries, nor
replays) × the steps each of them took × the time of one bare ``pymunk.Space.step`` on a stack of that
many tiles. Step times are measured here for stacks of 1–8 tiles (more with ``--max-tiles``), on a
settled stack built with altl's own space and tiles, and sessions are timed in the same run, in
alternating rounds, so that the ratio is taken under the same load. Times are CPU seconds of this
process (``time.process_time``), which other processes on the machine disturb less than wall time.

    python benchmarks/bench_physics.py [--quick] [--trials N] [--rounds R] [--json FILE] [--profile]

``--profile`` runs one more round of the current rules under cProfile and prints the cumulative time of
the session's parts (profiled times run about 1.7× slow; the shares are what to read).

Each configuration (``--config NAME=OVERRIDES``, default the current rules and altl 0.1's) runs the same
trials: random scenes of the bundled sandwich task (``--task`` for another), paper strategy, no noise.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import print_table, run_arguments, write_json  # noqa: E402

from altl.core.domain import Tile  # noqa: E402
from altl.evaluation.runner import _task, build_config, make_specs  # noqa: E402
from altl.files.bundled import bundled_task_paths  # noqa: E402
from altl.sessions import events as ev  # noqa: E402
from altl.sessions.loop import Session  # noqa: E402
from altl.sessions.runjson import run_json  # noqa: E402
from altl.teachers import OracleTeacher  # noqa: E402
from altl.world import table as table_module  # noqa: E402
from altl.world.physics import new_space, new_tile  # noqa: E402

DT_S = 1 / 240
CONFIGS = {"current": {}, "altl-0.1": {"rest_rule": "every-step", "demo_rule": "any"}}


def step_seconds(n_tiles: int, steps: int, tile: Tile | None = None) -> float:
    """CPU seconds of one bare ``Space.step`` on a settled stack of ``n_tiles`` tiles (8 × 3 cm unless
    ``tile`` is given)."""
    tile = tile or Tile(8.0, 3.0)
    space = new_space((-500.0, 500.0), 21.0, 30, 0.03)
    for k in range(n_tiles):
        space.add(*new_tile(tile, (0.0, 21.0 + tile.thickness_cm * (k + 0.5) + 0.01)))
    for _ in range(500):  # let it settle: a resting stack, as at the end of a placement
        space.step(DT_S)
    step = space.step
    t = time.process_time()
    for _ in range(steps):
        step(DT_S)
    return (time.process_time() - t) / steps


class Count:
    """Counts every placement made on any table (the teacher's tries and replays included)."""

    def __init__(self) -> None:
        self.placements = 0
        self.steps = 0
        self._place = table_module.Table.place

    def __enter__(self) -> Count:
        count, place = self, self._place

        def counted(table: Any, obj: Any, target: Any) -> Any:
            p = place(table, obj, target)
            count.placements += 1
            count.steps += p.steps
            return p

        table_module.Table.place = counted  # type: ignore[method-assign]
        return self

    def __exit__(self, *exc: object) -> None:
        table_module.Table.place = self._place  # type: ignore[method-assign]


def needed(events: list[ev.Event]) -> list[tuple[int, int]]:
    """(tiles on the table, steps) of every placement the session needed."""
    out = []
    for e in events:
        if isinstance(e, ev.DemonstrationGiven):
            out += [(k + 1, p.steps) for k, p in enumerate(e.placements)]
        elif isinstance(e, ev.ObjectPlaced):
            out.append((len(e.table.placed), e.placement.steps))
    return out


def run_round(specs: list[Any], floor: dict[int, float]) -> dict[str, float]:
    cpu = physics = wall = floor_s = 0.0
    placements = steps = 0
    with Count() as count:
        for spec in specs:
            task = _task(spec.task_path)
            events: list[ev.Event] = []
            t = time.process_time()
            config, rngs = build_config(spec, task)
            result = Session(config, OracleTeacher(task, config.options, rngs.teacher), rngs, events.append).run()
            run_json(result, task_path=spec.task_path)
            cpu += time.process_time() - t
            physics += result.physics_seconds
            wall += result.seconds
            for n, s in needed(events):
                floor_s += s * floor[min(n, max(floor))]
                placements += 1
                steps += s
    return {"cpu_ms": 1e3 * cpu / len(specs), "floor_ms": 1e3 * floor_s / len(specs), "ratio": cpu / floor_s,
            "physics_share": physics / wall, "needed_placements": placements / len(specs),
            "all_placements": count.placements / len(specs), "steps_per_needed": steps / placements,
            "steps_per_placement_all": count.steps / count.placements}


WHOLE = "the whole session (Session.run and the run JSON)"
PARTS = {  # (file suffix, function) → what it is
    WHOLE: ("sessions/loop.py", "run"),
    "Space.step (the floor's unit)": ("pymunk/space.py", "step"),
    "  of which Chipmunk's own cpSpaceStep": ("~", "<built-in method pymunk._chipmunk.cpSpaceStep>"),
    "the rest check around the steps (settle, minus steps)": ("world/rest.py", "settle_windowed"),
    "Table.place (settle included)": ("world/table.py", "place"),
    "Table.reset (a new space)": ("world/table.py", "reset"),
    "the oracle's demonstrations (placements included)": ("teachers/oracle.py", "demonstrate"),
    "learner: pairing": ("learning/learner.py", "pairing"),
    "learner: candidates": ("learning/learner.py", "candidates"),
    "learner: observe": ("learning/learner.py", "observe"),
    "learner: location query point": ("learning/location.py", "query_point"),
    "the loop's events and trace": ("sessions/loop.py", "_emit"),
    "the run JSON": ("sessions/runjson.py", "run_json"),
}


def profile_parts(specs: list[Any]) -> dict[str, float]:
    """Cumulative ms per session of ``PARTS`` over one profiled round of ``specs``."""
    import cProfile
    import pstats

    profile = cProfile.Profile()
    profile.runcall(run_round, specs, {1: 1.0})
    stats = pstats.Stats(profile).stats  # type: ignore[attr-defined]
    out = {}
    for name, (suffix, function) in PARTS.items():
        cumulative = sum(v[3] for (file, _, fn), v in stats.items() if file.endswith(suffix) and fn == function)
        out[name] = 1e3 * cumulative / len(specs)
    out["the rest check around the steps (settle, minus steps)"] -= out["Space.step (the floor's unit)"]
    out[WHOLE] += out["the run JSON"]
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--task", default=None, help="task file (default: the bundled sandwich task)")
    ap.add_argument("--max-tiles", type=int, default=8, help="largest stack whose step time is measured")
    ap.add_argument("--profile", action="store_true", help="print where a session's time goes (cProfile)")
    args, trials, rounds, info = run_arguments(ap, argv, trials=200, quick_trials=30)
    task = args.task or next(str(p) for p in bundled_task_paths() if Path(p).stem == "sandwich")
    sizes = list(range(1, args.max_tiles + 1))
    floors: list[dict[int, float]] = []
    results: dict[str, list[dict[str, float]]] = {name: [] for name in CONFIGS}
    specs = {name: make_specs([task], ["paper"], [0.0], trials=trials, seed=args.seed, scene="random", demos=1,
                              overrides=ov) for name, ov in CONFIGS.items()}
    run_round(specs["current"][:3], {1: 1e-6})  # warm-up: imports, the task file
    for r in range(rounds):
        floor = {n: step_seconds(n, 4000) for n in sizes}
        floors.append(floor)
        for name in CONFIGS:
            results[name].append(run_round(specs[name], floor))
            m = results[name][-1]
            print(f"  round {r + 1}, {name}: {m['cpu_ms']:.1f} ms per session, floor {m['floor_ms']:.1f} ms, "
                  f"ratio {m['ratio']:.2f}")

    print_table(["tiles on the table", *map(str, sizes)],
                [["µs per Space.step (median of rounds)",
                  *[1e6 * statistics.median(f[n] for f in floors) for n in sizes]]],
                "the floor: one bare Space.step on a settled stack (CPU time)")
    keys = ["cpu_ms", "floor_ms", "ratio", "physics_share", "needed_placements", "all_placements",
            "steps_per_needed", "steps_per_placement_all"]
    med = {name: {k: statistics.median(m[k] for m in rs) for k in keys} for name, rs in results.items()}
    print_table(
        ["rules", "ms per session", "floor ms", "session / floor", "min", "max", "physics %",
         "placements needed", "placements made", "steps per placement"],
        [[name, m["cpu_ms"], m["floor_ms"], m["ratio"], min(x["ratio"] for x in results[name]),
          max(x["ratio"] for x in results[name]), 100 * m["physics_share"], m["needed_placements"],
          m["all_placements"], m["steps_per_needed"]] for name, m in med.items()],
        f"{trials} sessions per round, {rounds} rounds ({Path(task).stem}, random scenes, paper strategy; medians)",
    )
    parts = profile_parts(specs["current"]) if args.profile else None
    if parts:
        print_table(["part", "ms per session (profiled)", "% of the session"],
                    [[name, ms, 100 * ms / parts[WHOLE]] for name, ms in parts.items()],
                    "where the current rules' session goes (cProfile cumulative times; parts overlap where one "
                    "calls another)")
    write_json(args.json, {"benchmark": "physics", "profile_ms": parts, "machine": info, "task": task, "trials": trials,
                           "rounds": rounds, "step_seconds": [{str(k): v for k, v in f.items()} for f in floors],
                           "configs": CONFIGS, "rounds_by_config": results, "median": med})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
