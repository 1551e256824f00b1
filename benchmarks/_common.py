"""Shared pieces of the benchmarks: synthetic domains and tasks, learner states, timing, reporting.

Not part of altl: the benchmarks import altl like any user would and never change it.
"""

from __future__ import annotations

import json
import os
import platform
import statistics
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from altl.core.domain import Action, Criteria, Domain, Expectation, SceneObject, Task, Tile
from altl.core.options import Options
from altl.learning.learner import Evidence, Learner
from altl.learning.strategies import get_strategy
from altl.world.scenes import random_scene

VALUES_PER_ATTRIBUTE = 4


# -- synthetic worlds ---------------------------------------------------------------------------
def synthetic_domain(m: int, k: int = VALUES_PER_ATTRIBUTE) -> Domain:
    """``m`` attributes ``a0 … a{m-1}`` with ``k`` values each; tiles by ``a0``."""
    attributes = tuple((f"a{i}", tuple(f"a{i}v{j}" for j in range(k))) for i in range(m))
    tiles = {f"a0v{j}": Tile(8.0 + 2.0 * j, 3.0 + 0.5 * j) for j in range(k)}
    return Domain(name=f"synthetic-{m}x{k}", attributes=attributes, tile_by="a0", tiles=tiles, surface_cm=21.0)


def synthetic_task(n_actions: int, m: int, rng: np.random.Generator, max_terms: int = 3) -> Task:
    """``n_actions`` actions, each with a random conjunction of 1…``max_terms`` attribute values."""
    domain = synthetic_domain(m)
    actions = []
    for i in range(n_actions):
        n_terms = int(rng.integers(1, min(max_terms, m) + 1))
        attrs = sorted(int(a) for a in rng.choice(m, size=n_terms, replace=False))
        terms = tuple((a, int(rng.integers(VALUES_PER_ATTRIBUTE))) for a in attrs)
        actions.append(Action(f"action {i + 1}", Criteria(terms), Expectation((0.0, 23.0 + 3.0 * i), (5.0, 2.0))))
    return Task(name=f"synthetic-{n_actions}a-{m}m", domain=domain, actions=tuple(actions))


def truth(task: Task, action: int, kind: str, obj: SceneObject | None, attribute: int | None) -> bool:
    """The ground-truth answer of a criteria query (what the oracle teacher says without noise)."""
    criteria = task.actions[action].criteria
    return criteria.accepts(obj) if kind == "label" else criteria.constrains(attribute)


@dataclass
class World:
    """A synthetic task, a scene, and a learner state on it, with the evidence that made the state."""

    task: Task
    scene: tuple[SceneObject, ...]
    learner: Learner
    evidence: list[tuple[int, Evidence]]  # (action, evidence) in the order applied
    answers: int  # criteria answers after the demonstration

    @property
    def sizes(self) -> list[int]:
        return [v.size for v in self.learner.spaces]


def make_world(n_actions: int, n_objects: int, m: int, seed: int, answers: int = 0) -> World:
    """One demonstration per action (each |V_i| = 2^m − 1), then ``answers`` ground-truth answers to
    the queries the paper strategy picks (the learner's own loop, without physics)."""
    rng = np.random.default_rng(seed)
    task = synthetic_task(n_actions, m, rng)
    scene = random_scene(task, rng, n_objects)
    options = Options()
    learner = Learner.start(task, options)
    evidence: list[tuple[int, Evidence]] = []
    for i, action in enumerate(task.actions):
        obj = task.domain.random_object(rng, fixed=action.criteria.as_mapping(task.domain))
        e = Evidence("demonstration", True, obj=obj)
        learner, _ = learner.observe(i, e)
        evidence.append((i, e))
    world = World(task, scene, learner, evidence, 0)
    strategy = get_strategy("paper")
    by_id = {o.id: o for o in scene}
    for _ in range(answers):
        choices = strategy.choose(world.learner.candidates(scene), rng)
        if not choices:
            break
        c = choices[0].candidate
        obj = by_id.get(c.object_id)
        answer = truth(task, c.action, c.kind, obj, c.attribute)
        e = (Evidence("label", answer, obj=obj) if c.kind == "label"
             else Evidence("feature", answer, attribute=c.attribute))
        world.learner, _ = world.learner.observe(c.action, e)
        world.evidence.append((c.action, e))
        world.answers += 1
    return world


def select(learner: Learner, scene, strategy, rng: np.random.Generator):
    """What one iteration of the learner does to choose a query (``altl.sessions.loop.Session._iterate``):
    the pairing (for the confidence), the candidate queries, and the strategy's choice."""
    pairing = learner.pairing(scene)
    choices = strategy.choose(learner.candidates(scene), rng)
    return pairing, choices


# -- timing -------------------------------------------------------------------------------------
def time_calls(fn: Callable[[], Any], repeats: int, min_seconds: float = 0.0) -> list[float]:
    """Wall-clock seconds of each call of ``fn`` (at least ``repeats`` calls, and ``min_seconds``)."""
    fn()  # warm-up: imports, caches, first-touch allocations
    out: list[float] = []
    start = time.perf_counter()
    while len(out) < repeats or time.perf_counter() - start < min_seconds:
        t = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t)
    return out


def median(values) -> float:
    return float(statistics.median(values))


def pct(values, q: float) -> float:
    return float(np.percentile(np.asarray(values, dtype=float), q))


# -- reporting ----------------------------------------------------------------------------------
def machine() -> dict[str, Any]:
    """The machine and the versions the figures were measured with."""
    import scipy

    try:
        import pymunk

        pymunk_version = pymunk.version
    except Exception:  # pragma: no cover - the selection benchmarks do not need pymunk
        pymunk_version = None
    cpu = platform.processor() or ""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    load = os.getloadavg() if hasattr(os, "getloadavg") else None
    import altl

    return {
        "nproc": os.cpu_count(),
        "cpu": cpu,
        "python": sys.version.split()[0],
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "pymunk": pymunk_version,
        "altl": altl.__version__,
        "platform": platform.platform(),
        "loadavg_at_start": [round(x, 2) for x in load] if load else None,
    }


def print_machine(info: dict[str, Any]) -> None:
    print(
        f"machine: nproc={info['nproc']}, {info['cpu']}; python {info['python']}, numpy {info['numpy']}, "
        f"scipy {info['scipy']}, pymunk {info['pymunk']}; altl {info['altl']}; load {info['loadavg_at_start']}"
    )


def print_table(headers: list[str], rows: list[list[Any]], title: str | None = None) -> None:
    """A plain fixed-width table (also valid Markdown, so it can be pasted into docs/)."""
    cells = [[_fmt(c) for c in r] for r in rows]
    widths = [max(len(h), *(len(r[j]) for r in cells)) if cells else len(h) for j, h in enumerate(headers)]
    if title:
        print(f"\n{title}\n")
    print("| " + " | ".join(h.ljust(w) for h, w in zip(headers, widths, strict=True)) + " |")
    print("|" + "|".join("-" * (w + 2) for w in widths) + "|")
    for r in cells:
        print("| " + " | ".join(c.rjust(w) for c, w in zip(r, widths, strict=True)) + " |")


def _fmt(x: Any) -> str:
    if isinstance(x, float):
        if x != x:
            return "n/a"
        if abs(x) >= 1e7:
            return f"{x:.2e}"
        if abs(x) >= 1000:
            return f"{x:,.0f}"
        if abs(x) >= 100:
            return f"{x:.1f}"
        if abs(x) >= 1:
            return f"{x:.2f}"
        return f"{x:.3g}"
    return str(x)


def write_json(path: str | None, doc: dict[str, Any]) -> None:
    if path:
        Path(path).write_text(json.dumps(doc, indent=2, default=float) + "\n")
        print(f"\nwrote {path}")


def run_arguments(ap: Any, argv: list[str] | None, *, trials: int,
                  quick_trials: int) -> tuple[Any, int, int, dict[str, Any]]:
    """Add the options every session benchmark takes (``--quick``, ``--trials``, ``--rounds``, ``--seed``,
    ``--json``), parse ``argv``, print the machine; return the arguments, trials, rounds and the machine."""
    ap.add_argument("--quick", action="store_true", help=f"{quick_trials} trials, 2 rounds")
    ap.add_argument("--trials", type=int, help=f"trials per round (default {trials}, quick {quick_trials})")
    ap.add_argument("--rounds", type=int, help="rounds per configuration (default 3, quick 2)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", metavar="FILE", help="write every figure as JSON")
    args = ap.parse_args(argv)
    info = machine()
    print_machine(info)
    return args, args.trials or (quick_trials if args.quick else trials), args.rounds or (2 if args.quick else 3), info
