"""Terminal drawings with rich: the paper's Table II, summaries, reports (the table: ``drawing``)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from rich.console import Group
from rich.text import Text

from altl.cli.drawing import draw_table
from altl.cli.fitting import AtWidth, Phrases, fit
from altl.cli.output import LiteralTable, percent, point
from altl.cli.table_two import row_labels, table_two

__all__ = ["draw_table", "learned_table", "render_check", "render_show", "row_labels", "summary_table", "table_two"]


def _ms(stats: dict[str, Any], digits: int = 1) -> str:
    if stats["mean"] is None:
        return "–"
    sd = "–" if stats["sd"] is None else f"{stats['sd']:.{digits}f}"  # one run: no sd
    return f"{stats['mean']:.{digits}f} ± {sd}"


def _mean(stats: dict[str, Any], digits: int = 1) -> str:
    return "–" if stats["mean"] is None else f"{stats['mean']:.{digits}f}"


def _share(rate: float | None) -> str:
    return "–" if rate is None else f"{rate:.0%}"


def _condition(s: dict[str, Any]) -> str:
    """Noise, recovery rule and assumed teacher error of a summary row, in few characters."""
    # without noise the default rule is left unsaid (nothing contradicts the oracle), any other is named
    text = f"{s['noise']:g}" + (f" {s['recovery']}" if s["noise"] > 0 or s["recovery"] != "rebuild" else "")
    eps = s.get("teacher_error", 0.0)
    return text + (f" ε{eps:g}" if eps else "")


def summary_table(summary: Sequence[dict[str, Any]]) -> AtWidth:
    """The summary of an evaluation as tables, laid out for the width they are printed at.

    The first holds what a reader looks for first, one row per (task, strategy, noise, recovery,
    assumed error): runs, how many of them the teacher stopped (when any row has such runs: every
    figure is over the others), the share correct and the teacher's answers (mean ± sd, every kind). The
    second, keyed by the row number, holds the details: the share wrong (runs that ended claiming
    criteria other than the truth), the learner's mean confidence (``sure``), answers by kind,
    executions, the bits the criteria answers had to tell and bits per answer, seconds per run, and the learned
    location models' Hellinger distance from the truth and the share of their placements the oracle
    accepts; below 110 columns those two location figures are a third table, so that each fits 80.
    Where a table is wider than the terminal, its last columns move to a table of their own that
    starts with ``#`` (the first keeps ``#`` and the task): no value is cut.
    """
    return AtWidth(lambda console, width: Group(*(
        fit(console, table, width, keep=2 if k == 0 else 1) for k, table in enumerate(_summary_tables(summary, width))
    )))


def _summary_tables(summary: Sequence[dict[str, Any]], width: int) -> list[LiteralTable]:
    from rich import box

    noisy = any(s["noise"] > 0 or s.get("teacher_error", 0.0) > 0 for s in summary)
    sure = any(s.get("confidence", {}).get("mean") is not None for s in summary)
    teachers = sorted({s.get("teacher", "oracle") for s in summary} - {"oracle"})  # a plug-in's, when not ours
    halted = any(s.get("stopped") for s in summary)  # runs ended from outside the learner, left out of the means
    title = f"altl evaluate — summary (means over {'the runs not stopped' if halted else 'runs'}" + (
        f"; teacher {', '.join(teachers)})" if teachers else ")")
    head = LiteralTable(title=title, box=box.SIMPLE_HEAD, pad_edge=False, padding=(0, 1, 0, 1), collapse_padding=True)
    rules = len({s["recovery"] for s in summary}) > 1  # noiseless rows of two rules are told apart by it too
    columns = ["#", "task", "strategy"] + (["noise"] if noisy or rules else []) + ["runs"] + (
        ["stopped"] if halted else []) + ["correct", "answers"]
    for col in columns:  # a task's name may wrap between its words, nothing else
        head.add_column(col, justify="left" if col in ("task", "strategy", "noise") else "right",
                        no_wrap=col != "task")
    wrong = noisy or any(s["wrong"] for s in summary)  # without noise too: a learner that trusts its own picks
    more = ["#"] + (["wrong"] if wrong else []) + (["sure"] if sure else [])
    more += ["label", "feature", "demo", "execs", "bits", "bits/ans", "s/run"]
    located = ["#", "hellinger", "loc ok"]
    if width >= 110:  # one details table fits; below that, the location models get their own
        more, located = more[:-1] + located[1:] + more[-1:], []
    details = [_plain_table("details (label/feature/demo: answers of each kind)", more)]
    if located:
        details.append(_plain_table("learned locations", located))
    for k, s in enumerate(summary, 1):
        a = s["answers"]
        conf = s.get("confidence", {}).get("mean")
        cells = {
            "#": str(k), "task": s["task"], "strategy": s["strategy"], "noise": _condition(s),
            "runs": str(s["runs"]), "stopped": str(s.get("stopped", 0)),
            "correct": _share(s["correct"]), "wrong": _share(s["wrong"]),
            "sure": "–" if conf is None else f"{conf:.0%}", "answers": _ms(a["total"]),
            "hellinger": _mean(s["hellinger"], 2),
            "loc ok": "–" if s["placement_accept"]["mean"] is None else f"{s['placement_accept']['mean']:.0%}",
            "label": _mean(a["label"]), "feature": _mean(a["feature"]), "demo": _mean(a["demo"]),
            "execs": _mean(s["executions"]), "bits": _mean(s["bound_bits"]),
            "bits/ans": _mean(s["efficiency"], 2), "s/run": _mean(s["seconds"], 3),
        }
        head.add_row(*[cells[c] for c in columns])
        for table, cols in zip(details, (more, located), strict=False):
            table.add_row(*[cells[c] for c in cols])
    return [head, *details]


def _plain_table(title: str, columns: Sequence[str]) -> LiteralTable:
    from rich import box

    t = LiteralTable(title=title, box=box.SIMPLE_HEAD, pad_edge=False, padding=(0, 1, 0, 1), collapse_padding=True)
    for col in columns:
        t.add_column(col, justify="right", no_wrap=True)
    return t


def criteria_phrases(text: str) -> Phrases:
    """Criteria in words (``color: blue, shape: triangle``), wrapping between their features only."""
    parts = text.split(", ")
    return Phrases([*(f"{p}," for p in parts[:-1]), parts[-1]])


def render_check(report: Any) -> AtWidth | Text:
    """``altl validate``'s report of one file."""
    head = Text()
    head.append("ok ", style="bold green")
    head.append(f"{report.path} — {report.kind} {report.name!r}\n")
    for fact in report.facts:
        head.append(f"  {fact}\n")
    if not report.stack:
        return head
    t = LiteralTable(title=head)
    for col in ("action", "object", "expected (x, z)", "settled (x, z)", "distance (std)"):
        t.add_column(col, no_wrap="x, z" in col)  # a point is read whole: the names wrap instead
    for s in report.stack:
        style = "yellow" if s.distance > 1.0 else ""
        t.add_row(s.label, s.object_text, f"({point(s.expected, 2)})", f"({point(s.settled, 2)})",
                  s.shown_distance(2, 1.0), style=style)
    if report.warnings:
        t.set_caption("\n".join(f"warning: {w}" for w in report.warnings), style="yellow")
    return AtWidth(lambda console, width: fit(console, t, width))  # narrow: the last columns in a further table


def render_show(task_name: str | None, scene: str | None, seed: int) -> AtWidth:
    """``altl show``: the scene parked on the table, the goal stack, and the ground truth, laid out for
    the width they are printed at (as ``teach`` draws the table)."""
    from altl.core.options import task_options
    from altl.core.rngs import make_rngs
    from altl.files.sourcemarks import locate_in
    from altl.files.taskfile import load_task, resolve_task
    from altl.world.checks import scene_problem
    from altl.world.scenes import default_scene, scene_objects
    from altl.world.stacks import canonical_objects
    from altl.world.table import Table

    path = resolve_task(task_name)
    task = load_task(path)
    name, objects = scene_objects(task, scene or default_scene(task), make_rngs(seed).scene,
                                  task_options(task).scene_objects)
    problem = scene_problem(task, name)
    if problem is not None:  # the file's scene is too wide to park: said at its line, as validate says it
        raise locate_in(path, problem)
    table = Table(task.domain, objects)
    for action, obj in zip(task.actions, canonical_objects(task), strict=True):
        table.place(obj, action.expectation.mean)
    t = LiteralTable(title=f"{task.name}: actions in execution order (bottom first)")
    for col in ("#", "label", "criteria (ground truth)", "location mean (x, z) cm", "std (cm)"):
        t.add_column(col)
    for k, a in enumerate(task.actions):
        e = a.expectation  # a point is read whole: its heading wraps instead
        t.add_row(str(k + 1), a.label, criteria_phrases(a.criteria.describe(task.domain)),
                  Phrases([f"({e.mean[0]:g}, {e.mean[1]:g})"]), Phrases([f"({e.std[0]:g}, {e.std[1]:g})"]))
    heading = Text(f"The goal stack of {task.name} (scene {name!r} parked beside it):\n", style="bold")
    tiles, parked = table.tiles(), table.parked
    return AtWidth(lambda console, width: Group(heading, draw_table(task.domain, tiles, parked, columns=width,
                                                                    picking=False),  # nothing to pick here
                                                fit(console, t, width, keep=2)))


def learned_table(result: Any) -> AtWidth:
    """What the robot knows at the end of a session, per action, laid out for the width it is printed
    at: a heading wraps between its words, a criterion, a probability and a point never."""
    task, learner = result.config.task, result.learner
    t = LiteralTable(title="What the robot learned")
    for col in ("#", "action", "criteria", "sure", "hypotheses left", "location mean (x, z) cm"):
        t.add_column(col, no_wrap=col in ("#", "sure"))
    sure = learner.map_probabilities()
    for i, action in enumerate(task.actions):
        crit = learner.learned_criteria(i)
        space = learner.spaces[i]
        loc = learner.locations[i]
        what: str | Phrases
        if crit is not None:
            what = criteria_phrases(crit.describe(task.domain))
        else:
            shown = [criteria_phrases(h.describe(task.domain)).phrases for h in space.hypotheses(limit=4)]
            if space.size > 4:
                shown.append(["…"])
            # each hypothesis but the last ends with the bar that parts it from the next
            what = Phrases([*(p for h in shown[:-1] for p in (*h[:-1], f"{h[-1]} |")), *shown[-1]]) if shown \
                else "(no example yet)"
        mean = Phrases([f"({point(loc.mean, 1)})"]) if loc.n else "–"
        # sure: the probability of its most probable criteria, which with several left is one of them
        t.add_row(str(i + 1), action.label, what, percent(sure[i]), str(space.size), mean)
    return AtWidth(lambda console, width: fit(console, t, width, keep=2))
