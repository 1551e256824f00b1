"""Batch runs with the simulated teacher, their per-run JSON (design §6) and the summary.

A trial is described by a picklable ``TrialSpec`` and computed by ``run_trial`` alone, so trials
can run in any process (``--workers``) or on a cluster and still give the same runs for a seed.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from altl.core.domain import Task
from altl.core.options import task_options
from altl.core.rngs import make_rngs
from altl.core.version import __version__
from altl.evaluation.quality import location_quality
from altl.sessions.loop import Session
from altl.sessions.runs import SessionConfig, SessionResult
from altl.teachers import OracleTeacher
from altl.world.scenes import default_scene, scene_objects

ANSWER_KINDS = ("demo", "label", "feature", "location", "total")


@dataclass(frozen=True)
class TrialSpec:
    """One simulated session: which task, strategy, noise, scene and seed."""

    task_path: str
    strategy: str = "paper"
    noise: float = 0.0
    scene: str | None = None
    seed: int = 0
    trial: int = 0
    demos: int = 1
    overrides: tuple[tuple[str, Any], ...] = ()
    recovery: str = "rebuild"
    record_dir: str | None = None


_TASKS: dict[str, Task] = {}


def _task(path: str) -> Task:
    from altl.files.taskfile import load_task

    if path not in _TASKS:
        _TASKS[path] = load_task(Path(path))
    return _TASKS[path]


def build_config(spec: TrialSpec, task: Task) -> tuple[SessionConfig, Any]:
    """The session config of a trial, and its generators."""
    options = task_options(task, dict(spec.overrides))
    rngs = make_rngs(spec.seed, spec.trial)
    scene_name, scene = scene_objects(task, spec.scene or default_scene(task), rngs.scene,
                                     options.scene_objects)
    config = SessionConfig(
        task=task, scene_name=scene_name, scene=scene, options=options, strategy=spec.strategy,
        seed=spec.seed, trial=spec.trial, demos=spec.demos, noise=spec.noise, recovery=spec.recovery,
    )
    return config, rngs


def run_trial(spec: TrialSpec) -> dict[str, Any]:
    """Run one trial and return its JSON run (design §6)."""
    task = _task(spec.task_path)
    config, rngs = build_config(spec, task)
    teacher = OracleTeacher(task, config.options, rngs.teacher, noise=spec.noise)
    if spec.record_dir:
        from altl.files.recording import recorded_session

        name = f"{task.name}-{spec.strategy}-n{spec.noise:g}-s{spec.seed}-t{spec.trial:04d}.mcap"
        with recorded_session(Path(spec.record_dir) / name) as emit:
            result = Session(config, teacher, rngs, emit).run()
        run = run_json(result, task_path=spec.task_path)
        run["session_file"] = str(Path(spec.record_dir) / name)
        return run
    result = Session(config, teacher, rngs).run()
    return run_json(result, task_path=spec.task_path)


def _learned(result: SessionResult) -> list[dict[str, Any]]:
    task = result.config.task
    out = []
    for i, action in enumerate(task.actions):
        crit = result.learner.learned_criteria(i)
        loc = result.learner.locations[i]
        out.append(
            {
                "label": action.label,
                "criteria": crit.as_mapping(task.domain) if crit is not None else None,
                "remaining": result.learner.spaces[i].size,
                "mean": loc.mean.tolist() if loc.n else None,
                "cov": loc.cov.tolist(),
                "n": loc.n,
            }
        )
    return out


def run_json(result: SessionResult, task_path: str | None = None) -> dict[str, Any]:
    """The design §6 run object of a finished session."""
    c = result.config
    trace = [
        {
            "iteration": t.iteration,
            "V": t.V,
            "action": t.action,
            "label": t.label,
            "query": t.query,
            "answer": t.answer,
            "info_gain": t.info_gain,
            "n_best": t.n_best,
            "confidence": t.confidence,
            "location": t.location,
            "execution": t.execution,
            "V_after": t.V_after,
        }
        for t in result.trace
    ]
    criteria_answers = result.queries["label"] + result.queries["feature"]
    bound = result.bound_bits
    return {
        "task": c.task.name,
        "task_file": task_path,
        "strategy": c.strategy,
        "noise": c.noise,
        "recovery": c.recovery,
        "scene": c.scene_name,
        "scene_objects": [
            {"id": o.id, **c.task.domain.object_values(o)} for o in c.scene
        ],
        "seed": c.seed,
        "trial": c.trial,
        "demos": c.demos,
        "converged": result.converged,
        "correct": result.correct,
        "stopped_by": result.stopped_by,
        "queries": dict(result.queries),
        "executions": result.executions,
        "version_space": result.version_space,
        "trace": trace,
        "learned": _learned(result),
        "bound_bits": None if math.isnan(bound) else bound,
        "efficiency": (bound / criteria_answers) if criteria_answers and not math.isnan(bound) else None,
        "contradictions": result.contradictions,
        "location_quality": location_quality(result),
        "seconds": result.seconds,
        "physics_seconds": result.physics_seconds,
    }


def make_specs(
    task_paths: Sequence[str],
    strategies: Sequence[str],
    noises: Sequence[float],
    *,
    trials: int,
    seed: int,
    scene: str | None,
    demos: int,
    overrides: dict[str, Any] | None = None,
    recoveries: Sequence[str] = ("rebuild",),
    record_dir: str | None = None,
) -> list[TrialSpec]:
    """Every (task, strategy, noise, recovery, trial): the same trial number sees the same scene
    and teacher draws whatever the strategy, so strategies are compared on equal terms."""
    ov = tuple(sorted((overrides or {}).items()))
    return [
        TrialSpec(p, s, n, scene, seed, t, demos, ov, r, record_dir)
        for p in task_paths
        for s in strategies
        for n in noises
        for r in (recoveries if n > 0 else recoveries[:1])
        for t in range(trials)
    ]


@dataclass
class Progress:
    """A progress callback: ``advance(run)`` after each finished trial."""

    advance: Callable[[dict[str, Any]], None] = field(default=lambda run: None)


def run_trials(specs: Sequence[TrialSpec], workers: int = 1, progress: Progress | None = None,
               dask_address: str | None = None) -> list[dict[str, Any]]:
    """Run every spec; the runs come back in spec order whatever the workers."""
    progress = progress or Progress()
    if dask_address:
        from altl.evaluation.distributed import run_on_dask

        return run_on_dask(run_trial, specs, dask_address, progress.advance)
    if workers <= 1:
        runs = []
        for spec in specs:
            runs.append(run_trial(spec))
            progress.advance(runs[-1])
        return runs
    from concurrent.futures import ProcessPoolExecutor
    from multiprocessing import get_context

    runs: list[dict[str, Any] | None] = [None] * len(specs)
    with ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn")) as pool:
        futures = {pool.submit(run_trial, s): k for k, s in enumerate(specs)}
        from concurrent.futures import as_completed

        for fut in as_completed(futures):
            runs[futures[fut]] = fut.result()
            progress.advance(runs[futures[fut]])
    return [r for r in runs if r is not None]


def _stats(values: Iterable[float]) -> dict[str, float]:
    v = np.array([x for x in values if x is not None], dtype=float)
    if v.size == 0:
        return {"mean": None, "sd": None, "max": None}
    return {"mean": float(v.mean()), "sd": float(v.std(ddof=1)) if v.size > 1 else 0.0, "max": float(v.max())}


def summarize(runs: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """One row per (task, strategy, noise, recovery): rates, answers by kind, executions, time."""
    groups: dict[tuple, list[dict[str, Any]]] = {}
    for r in runs:
        groups.setdefault((r["task"], r["strategy"], r["noise"], r["recovery"]), []).append(r)
    out = []
    for (task, strategy, noise, recovery), rs in groups.items():
        n = len(rs)
        quality = [r["location_quality"] for r in rs if r.get("location_quality")]
        out.append(
            {
                "task": task,
                "strategy": strategy,
                "noise": noise,
                "recovery": recovery,
                "runs": n,
                "converged": sum(r["converged"] for r in rs) / n,
                "correct": sum(r["correct"] for r in rs) / n,
                "wrong": sum(r["converged"] and not r["correct"] for r in rs) / n,
                "answers": {k: _stats(r["queries"][k] for r in rs) for k in ANSWER_KINDS},
                "criteria_answers": _stats(r["queries"]["label"] + r["queries"]["feature"] for r in rs),
                "executions": _stats(r["executions"] for r in rs),
                "bound_bits": _stats(r["bound_bits"] for r in rs),
                "efficiency": _stats(r["efficiency"] for r in rs),
                "contradictions": _stats(len(r["contradictions"]) for r in rs),
                "hellinger": _stats(q["hellinger"] for q in quality),
                "placement_accept": _stats(q["accepted_share"] for q in quality),
                "seconds": _stats(r["seconds"] for r in rs),
            }
        )
    return out


def report(runs: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """The ``--json`` document: ``{"altl_version", "runs", "summary"}``."""
    return {"altl_version": __version__, "runs": list(runs), "summary": summarize(runs)}
