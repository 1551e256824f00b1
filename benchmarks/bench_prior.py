"""Criteria answers per strategy and prior, beside the fewest that could have isolated the truth.

The learner's own loop without physics: per action ``--demos`` demonstrations (objects drawn to meet
the true criteria, the other attributes uniform; the default 2 is the first demonstration and the
one demonstration query ``altl evaluate`` makes), then truthful answers to the queries a rule picks
until every |V_i| = 1. Every rule sees the same worlds, scenes and demonstrations. Three learners:

- ``uniform``: the paper's prior;
- ``sparse``: ``criteria_prior=sparse`` (μ = ``prior_mean_attributes``, 2 by default);
- ``sparse+scene``: that and ``solvable_scenes=true``.

Rules: altl's ``paper`` and ``random``, and two tried here beside them (not part of altl, since
neither asked fewer questions): ``lookahead``, two-step lookahead of expected information over the
six best one-step candidates, and ``progress``, the expected drop of log2 |V_i| (what the trusting
learner's stop rule counts) with the answer probabilities of the posterior.

Worlds: synthetic tasks (``_common.synthetic_domain``: 4 values per attribute) with truths of
``--terms`` attributes, and the bundled tasks with their own truths on random scenes.

A teacher who errs: ``--noise P`` flips each answer with probability P (from a stream of its own,
seeded by the world), and ``--teacher-error E`` is the error rate the learner assumes; it then stops
when its confidence reaches ``--stop`` (``stop_confidence``, 0.965 by default) instead of at one
hypothesis per action, and the table gives the share right beside the mean confidence. With E = 0
an answer that contradicts the earlier ones is ignored (the ``none`` rule).

    python benchmarks/bench_prior.py [--quick] [--worlds N] [--terms 1-3] [--demos N] [--rules R,...]
        [--learners L,...] [--sizes AxOxM,...] [--noise P] [--teacher-error E] [--stop S]
        [--no-bundled] [--json FILE]
"""

from __future__ import annotations

import argparse
import contextlib
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import print_table, synthetic_domain, truth, write_json  # noqa: E402

from altl.core.domain import Action, Criteria, Expectation, SceneObject, Task  # noqa: E402
from altl.core.options import Options  # noqa: E402
from altl.errors import ContradictionError  # noqa: E402
from altl.files.bundled import bundled_task_paths  # noqa: E402
from altl.files.taskfile import load_task  # noqa: E402
from altl.learning.learner import Evidence, Learner  # noqa: E402
from altl.learning.min_answers import min_answers  # noqa: E402
from altl.learning.queries import Candidate, binary_entropy  # noqa: E402
from altl.learning.strategies import get_strategy  # noqa: E402
from altl.learning.version_space import VersionSpace  # noqa: E402
from altl.world.scenes import random_scene  # noqa: E402

LEARNERS = {"uniform": {}, "sparse": {"criteria_prior": "sparse"},
            "sparse+scene": {"criteria_prior": "sparse", "solvable_scenes": True}}
SIZES = [(4, 12, 10), (8, 12, 12), (8, 12, 16)]  # (actions, objects, attributes)
QUICK_SIZES = [(4, 12, 10)]
Rule = Callable[[Learner, Sequence[SceneObject], np.random.Generator], Candidate | None]


# -- the rules tried beside altl's ---------------------------------------------------------------
def _best_gain(space: VersionSpace, scene: Sequence[SceneObject]) -> float:
    """The highest one-step information of any query about this action (0 when it is known)."""
    if space.size <= 1:
        return 0.0
    votes, probs = space.votes(scene)
    counts = space.feature_counts()
    gains = [0.0]
    for share, ok in ((probs, (votes > 0) & (votes < space.size)),
                      (space.feature_shares(), (counts > 0) & (counts < space.size))):
        if ok.any():
            gains.append(float(binary_entropy(share[ok]).max()))
    return max(gains)


def _outcomes(space: VersionSpace, c: Candidate, by_id: dict) -> list[tuple[float, VersionSpace]]:
    if c.kind == "label":
        obj = by_id[c.object_id]
        p = float(space.vote_probabilities([obj])[0])
        return [(p, space.with_label(obj, True)), (1 - p, space.with_label(obj, False))]
    assert c.attribute is not None
    p = float(space.feature_shares()[c.attribute])
    return [(p, space.with_feature(c.attribute, True)), (1 - p, space.with_feature(c.attribute, False))]


def lookahead(learner: Learner, scene: Sequence[SceneObject], rng: np.random.Generator) -> Candidate | None:
    """Two-step lookahead: this answer's information plus the best next one's, expected."""
    candidates = sorted(learner.candidates(scene), key=lambda c: -c.gain)[:6]
    by_id = {o.id: o for o in scene}
    best = [_best_gain(v, scene) for v in learner.spaces]
    scored = []
    for c in candidates:
        others = max([b for i, b in enumerate(best) if i != c.action], default=0.0)
        after = sum(p * max(others, _best_gain(v, scene)) for p, v in _outcomes(learner.spaces[c.action], c, by_id))
        scored.append((c.gain + after, c))
    return max(scored, key=lambda s: s[0])[1] if scored else None


def progress(learner: Learner, scene: Sequence[SceneObject], rng: np.random.Generator) -> Candidate | None:
    """The expected drop of log2 |V_i|, answers predicted by the posterior."""
    by_id = {o.id: o for o in scene}
    scored = []
    for c in learner.candidates(scene):
        n = learner.spaces[c.action].size
        drop = sum(p * np.log2(n / v.size) for p, v in _outcomes(learner.spaces[c.action], c, by_id) if p > 0)
        scored.append((drop, c))
    return max(scored, key=lambda s: s[0])[1] if scored else None


def altl_rule(name: str) -> Rule:
    strategy = get_strategy(name)

    def rule(learner: Learner, scene: Sequence[SceneObject], rng: np.random.Generator) -> Candidate | None:
        choices = strategy.choose(learner.candidates(scene), rng)
        return choices[0].candidate if choices else None

    return rule


RULES: dict[str, Rule] = {"paper": altl_rule("paper"), "random": altl_rule("random"),
                          "lookahead": lookahead, "progress": progress}


# -- worlds and runs -----------------------------------------------------------------------------
def synthetic(n_actions: int, m: int, terms: tuple[int, int], rng: np.random.Generator) -> Task:
    domain = synthetic_domain(m)
    actions = []
    for i in range(n_actions):
        k = int(rng.integers(terms[0], min(terms[1], m) + 1))
        attrs = sorted(int(a) for a in rng.choice(m, size=k, replace=False))
        crit = Criteria(tuple((a, int(rng.integers(len(domain.attributes[a][1])))) for a in attrs))
        actions.append(Action(f"action {i + 1}", crit, Expectation((0.0, 23.0 + 3.0 * i), (5.0, 2.0))))
    return Task(name=f"synthetic-{n_actions}a-{m}m", domain=domain, actions=tuple(actions))


@dataclass(frozen=True)
class Teacher:
    """How the answers are given: flipped with probability ``noise``; the error rate the learner assumes
    (``teacher_error``) and its ``stop_confidence``; at most ``max_answers`` of them."""

    noise: float = 0.0
    teacher_error: float = 0.0
    stop: float | None = None
    max_answers: int = 2000


def run(task: Task, scene: Sequence[SceneObject], demos: list[list[SceneObject]], learner_name: str,
        rule: Rule, seed: int, teacher: Teacher = Teacher()) -> dict:
    """One learner on one world: criteria answers until it is done, min_answers, right or not, and
    its confidence at the end."""
    overrides: dict[str, object] = dict(LEARNERS[learner_name])
    if teacher.teacher_error:
        overrides["teacher_error"] = teacher.teacher_error
        if teacher.stop is not None:
            overrides["stop_confidence"] = teacher.stop
    options = Options().with_overrides(overrides)
    learner = Learner.start(task, options)
    for demo in demos:
        for i, obj in enumerate(demo):
            learner, _ = learner.observe(i, Evidence("demonstration", True, obj=obj))
    if options.solvable_scenes:
        learner, _ = learner.with_scene(scene)
    fewest = min_answers(learner, [a.criteria for a in task.actions], scene)
    rng, by_id, answers = np.random.default_rng(seed), {o.id: o for o in scene}, 0
    flips = np.random.default_rng([seed, 1])  # the teacher's mistakes: a stream the rule never reads
    while not learner.done and answers < teacher.max_answers:
        c = rule(learner, scene, rng)
        if c is None:
            break
        obj = by_id.get(c.object_id) if c.object_id is not None else None
        said = truth(task, c.action, c.kind, obj, c.attribute)
        if teacher.noise and flips.random() < teacher.noise:
            said = not said
        e = Evidence("label", said, obj=obj) if c.kind == "label" else Evidence("feature", said, attribute=c.attribute)
        answers += 1
        with contextlib.suppress(ContradictionError):  # only a trusting learner meets one: ignored
            learner, _ = learner.observe(c.action, e)
    right = all(learner.learned_criteria(i) == a.criteria for i, a in enumerate(task.actions))
    return {"answers": answers, "min_answers": fewest, "right": right, "confidence": learner.confidence()}


WORLDS_APART = 1_000_000  # a seed's worlds and rule draws: from 1000 + this × seed, apart from every other seed's


def worlds(kind: str, n: int, terms: tuple[int, int], n_demos: int, seed: int = 0):
    """``n`` (task, scene, demonstrations) for one row: a synthetic size or a bundled task's path; each
    ``seed`` draws other worlds (0: the ones the docs' tables show)."""
    for w in range(n):
        rng = np.random.default_rng(1000 + w + WORLDS_APART * seed)
        if kind.startswith("synthetic"):
            a, o, m = (int(x) for x in kind.split(":")[1].split("x"))
            task = synthetic(a, m, terms, rng)
            scene = random_scene(task, rng, o)
        else:
            task = load_task(Path(kind))
            scene = random_scene(task, rng, Options().with_overrides(task.options).scene_objects)
        demos = [[task.domain.random_object(rng, fixed=x.criteria.as_mapping(task.domain)) for x in task.actions]
                 for _ in range(n_demos)]
        yield task, scene, demos


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="one synthetic size, few worlds")
    p.add_argument("--worlds", type=int, default=40, help="worlds (random truths, scenes, demonstrations) per row")
    p.add_argument("--terms", default="1-3", help="attributes the synthetic truths constrain, LOW-HIGH")
    p.add_argument("--demos", type=int, default=2, help="demonstrations per action before the questions")
    p.add_argument("--rules", default="paper,random,lookahead,progress")
    p.add_argument("--learners", default=",".join(LEARNERS), help="of " + ", ".join(LEARNERS))
    p.add_argument("--sizes", help="synthetic worlds as ACTIONSxOBJECTSxATTRIBUTES,... (default: "
                   + ", ".join("x".join(map(str, size)) for size in SIZES) + ")")
    p.add_argument("--noise", type=float, default=0.0, help="probability that the teacher flips an answer")
    p.add_argument("--teacher-error", type=float, default=0.0, help="the error rate the learner assumes")
    p.add_argument("--stop", type=float, help="stop_confidence of a learner that assumes errors (default 0.965)")
    p.add_argument("--no-bundled", action="store_true", help="synthetic worlds only")
    p.add_argument("--seed", type=int, default=0, help="draws other worlds and other random choices of the rules")
    p.add_argument("--json", help="write the rows here")
    args = p.parse_args(argv)
    lo, hi = (int(x) for x in args.terms.split("-"))
    n = 8 if args.quick else args.worlds
    teacher = Teacher(args.noise, args.teacher_error, args.stop)
    sizes = [tuple(int(x) for x in size.split("x")) for size in args.sizes.split(",")] if args.sizes else (
        QUICK_SIZES if args.quick else SIZES)
    kinds = [f"synthetic:{a}x{o}x{m}" for a, o, m in sizes]
    if not args.no_bundled:
        kinds += [str(path) for path in bundled_task_paths()]
    rows, table = [], []
    for kind in kinds:
        cases = list(worlds(kind, n, (lo, hi), args.demos, args.seed))
        base = None
        for rule in args.rules.split(","):
            for learner_name in args.learners.split(","):
                t0 = time.perf_counter()
                out = [run(task, scene, demos, learner_name, RULES[rule], w + WORLDS_APART * args.seed, teacher)
                       for w, (task, scene, demos) in enumerate(cases)]
                answers = float(np.mean([r["answers"] for r in out]))
                fewest = float(np.mean([r["min_answers"] for r in out]))
                base = base if base is not None else answers  # the first row: paper, uniform
                row = {"world": kind if kind.startswith("synthetic") else Path(kind).stem, "rule": rule,
                       "learner": learner_name, "worlds": len(out), "answers": answers, "min_answers": fewest,
                       "answers_over_min": answers / fewest, "vs_uniform_paper": answers / base,
                       "right": float(np.mean([r["right"] for r in out])),
                       "confidence": float(np.mean([r["confidence"] for r in out])),
                       "below_min": sum(r["answers"] < r["min_answers"] for r in out),
                       "seconds": time.perf_counter() - t0}
                rows.append(row)
                table.append([row["world"], rule, learner_name, answers, fewest, row["answers_over_min"],
                              row["vs_uniform_paper"], row["right"], row["confidence"]])
                print(f"{row['world']} {rule} {learner_name}: {answers:.2f} answers, min {fewest:.2f}",
                      file=sys.stderr, flush=True)
    erring = f", noise {teacher.noise:g}, assumed error {teacher.teacher_error:g}" if (
        teacher.noise or teacher.teacher_error) else ""
    print_table(["world", "rule", "learner", "answers", "min_answers", "answers/min", "× uniform paper", "right",
                 "mean confidence"], table,
                title=f"criteria answers until done (truths of {lo}-{hi} attributes, {args.demos} demos{erring})")
    write_json(args.json, {"terms": [lo, hi], "demos": args.demos, "noise": teacher.noise,
                           "teacher_error": teacher.teacher_error, "stop": teacher.stop, "rows": rows})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
