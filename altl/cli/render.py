"""Terminal drawings with rich: the paper's Table II, summaries, reports (the table: ``drawing``)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from rich.console import Group
from rich.text import Text

from altl.cli.drawing import draw_table
from altl.cli.output import LiteralTable, percent

__all__ = ["draw_table", "learned_table", "render_check", "render_show", "summary_table", "table_two"]


def _query_text(q: dict[str, Any] | None, compact: bool = False) -> str:
    if q is None:
        return "NONE"
    if q["kind"] == "demo":
        return "<Demo>"
    ref = "obj " if compact else "Obj ID "
    if q["kind"] == "label":
        return f"<Label, {ref}{q['object']}>"
    obj = f"{ref}{q['object']}, " if q["object"] is not None else ""
    return f"<Feature, {obj}{q['feature']}: {q['value']}>"


def _point(xz: Sequence[float], digits: int, sep: str = ", ") -> str:
    """``x, z`` in cm to ``digits`` decimals; what rounds to zero is ``0``, never ``-0``."""
    return sep.join(f"{round(float(v), digits) + 0.0:.{digits}f}" for v in xz)


def _yes_no(answer: bool | None) -> str:
    return "" if answer is None else ("Yes" if answer else "No")


def initial_demos(run: dict[str, Any]) -> int:
    """How many demonstrations were given before active learning (a run without ``demos``: the |V| entries
    that no trace row accounts for)."""
    vs = run["version_space"]
    return min(run.get("demos", len(vs) - len(run["trace"])), len(vs))


def row_labels(run: dict[str, Any]) -> list[str]:
    """The name of each trace row in Table II: ``Demo k`` for a demonstration the robot asked for
    (numbered after those given first), ``AL n`` for a question and for the row where it stopped."""
    names, demos, al = [], initial_demos(run), 0
    for e in run["trace"]:
        if e["query"] is not None and e["query"]["kind"] == "demo":
            demos += 1
            names.append(f"Demo {demos}")
        else:
            al += 1
            names.append(f"AL {al}")
    return names


def _settings(run: dict[str, Any]) -> str:
    """What of a run's settings is not the default, for its title: a batch's tables are told apart by it."""
    parts = [f"teacher {run['teacher']}" if run.get("teacher", "oracle") != "oracle" else "",
             f"noise {run['noise']:g}" if run.get("noise") else "",
             f"teacher error {run['teacher_error']:g}" if run.get("teacher_error") else "",
             f"recovery {run['recovery']}" if run.get("recovery", "rebuild") != "rebuild" else ""]
    return "".join(f", {p}" for p in parts if p)


def table_two(run: dict[str, Any], *, title: str | None = None, width: int = 200,
              notes: Sequence[str] = ()) -> LiteralTable:
    """The paper's Table II for one run: iteration, |V|, action, label, query, response, gain, and
    where the queried tile settled and whether the teacher accepted that place.

    The maximum gain is followed by how many queries tied for it. Below 110 columns the placement is
    compact ("yes (-3,29)"); below 100 the headings are short and the action number is left out (the
    label names the action), so that every column fits in 80. ``notes`` (undos, contradictions, with
    their iteration) are listed under the table.
    """
    compact, short_place = width < 100, width < 110
    # No min_width on wrapping columns: rich applies it after fitting the table to the terminal,
    # and the right end was then cut off.
    t = LiteralTable(title=title or f"{run['task']} — {run['strategy']}{_settings(run)}, scene {run['scene']}, "
                  f"seed {run['seed']}, trial {run['trial']}", title_justify="left")
    columns: list[tuple[str, dict[str, Any]]] = [
        ("Iter" if compact else "Iteration", {"no_wrap": True}),
        ("|V|", {"justify": "right", "min_width": 3}),
        *([] if compact else [("Action", {"no_wrap": True})]),
        ("Object" if compact else "Object label", {}),
        ("Query" if compact else "Query generated", {}),
        ("Ans" if compact else "Response", {}),
        ("Gain (ties)" if compact else "Max info gain", {"justify": "right", "no_wrap": True}),
        ("Placed" if short_place else "Placed: ok?", {}),
    ]
    for head, kw in columns:
        t.add_column(head, **kw)

    def add(iteration: str, v: str, action: str, label: str, query: str, answer: str, gain: str,
            placed: str) -> None:
        t.add_row(iteration, v, *([] if compact else [action]), label, query, answer, gain, placed)

    vs = run["version_space"]
    n_initial, labels = initial_demos(run), row_labels(run)
    for k in range(n_initial):
        add(f"Demo {k + 1}", str(vs[k]), "", "", "", "", "", "")
    for e, name in zip(run["trace"], labels, strict=True):
        q = e["query"]
        if q is not None and q["kind"] == "demo":
            conf = f"<Demo, conf. {e['confidence']:.4f}>" if compact else f"<Demo, confidence {e['confidence']:.4f}>"
            add(f"{name}*" if compact else f"{name} (asked)", str(e["V"]), "Task", "", conf,
                _yes_no(e["answer"]), "n/a", "")
            continue
        gain = "" if e["info_gain"] is None else f"{e['info_gain']:.{4 if compact else 6}f}"
        if e.get("n_best") and e["n_best"] > 1:
            gain += f" ({e['n_best']})"
        loc = e.get("location")
        loc_text = ""
        if loc:
            loc_text = (f"{_yes_no(loc['answer']).lower()} ({_point(loc['settled'], 0, ',')})" if short_place
                        else f"({_point(loc['settled'], 1)}) {_yes_no(loc['answer'])}")
        action = "" if e["action"] is None else f"Action {e['action'] + 1}"
        add(name, str(e["V"]), action, e["label"] or "", _query_text(q, compact), _yes_no(e["answer"]),
            gain, loc_text)
    caption = list(notes)
    if compact and any(e["query"] is not None and e["query"]["kind"] == "demo" for e in run["trace"]):
        caption.insert(0, "* asked for by the robot (a demonstration query)")
    if caption:
        t.set_caption("\n".join(caption), justify="left")
    return t


def _ms(stats: dict[str, Any], digits: int = 1) -> str:
    if stats["mean"] is None:
        return "–"
    return f"{stats['mean']:.{digits}f} ± {stats['sd']:.{digits}f}"


def _mean(stats: dict[str, Any], digits: int = 1) -> str:
    return "–" if stats["mean"] is None else f"{stats['mean']:.{digits}f}"


def _condition(s: dict[str, Any]) -> str:
    """Noise, recovery rule and assumed teacher error of a summary row, in few characters."""
    # without noise the default rule is left unsaid (nothing contradicts the oracle), any other is named
    text = f"{s['noise']:g}" + (f" {s['recovery']}" if s["noise"] > 0 or s["recovery"] != "rebuild" else "")
    eps = s.get("teacher_error", 0.0)
    return text + (f" ε{eps:g}" if eps else "")


def summary_table(summary: Sequence[dict[str, Any]], width: int = 200) -> Group:
    """The summary of an evaluation as tables that each fit 80 columns.

    The first holds what a reader looks for first, one row per (task, strategy, noise, recovery,
    assumed error): runs, the share correct and the teacher's answers (mean ± sd, every kind). The
    second, keyed by the row number, holds the details: the share wrong (runs that ended claiming
    criteria other than the truth), the learner's mean confidence (``sure``), answers by kind,
    executions, the bits the criteria answers had to tell and bits per answer, seconds per run, and the learned
    location models' Hellinger distance from the truth and the share of their placements the oracle
    accepts; below 110 columns those two location figures are a third table, so that each fits 80.
    """
    from rich import box

    noisy = any(s["noise"] > 0 or s.get("teacher_error", 0.0) > 0 for s in summary)
    sure = any(s.get("confidence", {}).get("mean") is not None for s in summary)
    teachers = sorted({s.get("teacher", "oracle") for s in summary} - {"oracle"})  # a plug-in's, when not ours
    title = "altl evaluate — summary (means over runs" + (f"; teacher {', '.join(teachers)})" if teachers else ")")
    head = LiteralTable(title=title, title_justify="left",
                     box=box.SIMPLE_HEAD, pad_edge=False, padding=(0, 1, 0, 1), collapse_padding=True)
    rules = len({s["recovery"] for s in summary}) > 1  # noiseless rows of two rules are told apart by it too
    columns = ["#", "task", "strategy"] + (["noise"] if noisy or rules else []) + ["runs", "correct", "answers"]
    for col in columns:
        head.add_column(col, justify="left" if col in ("task", "strategy", "noise") else "right",
                        no_wrap=col not in ("task",), overflow="fold")
    more = ["#"] + (["wrong"] if noisy else []) + (["sure"] if sure else [])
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
            "runs": str(s["runs"]), "correct": f"{s['correct']:.0%}", "wrong": f"{s['wrong']:.0%}",
            "sure": "–" if conf is None else f"{conf:.0%}", "answers": _ms(a["total"]),
            "hellinger": _mean(s["hellinger"], 2),
            "loc ok": "–" if s["placement_accept"]["mean"] is None else f"{s['placement_accept']['mean']:.0%}",
            "label": _mean(a["label"]), "feature": _mean(a["feature"]), "demo": _mean(a["demo"]),
            "execs": _mean(s["executions"]), "bits": _mean(s["bound_bits"]),
            "bits/ans": _mean(s["efficiency"], 2), "s/run": f"{s['seconds']['mean']:.3f}",
        }
        head.add_row(*[cells[c] for c in columns])
        for table, cols in zip(details, (more, located), strict=False):
            table.add_row(*[cells[c] for c in cols])
    return Group(head, *details)


def _plain_table(title: str, columns: Sequence[str]) -> LiteralTable:
    from rich import box

    t = LiteralTable(title=title, title_justify="left", box=box.SIMPLE_HEAD, pad_edge=False,
                  padding=(0, 1, 0, 1), collapse_padding=True)
    for col in columns:
        t.add_column(col, justify="right", no_wrap=True)
    return t


def render_check(report: Any) -> LiteralTable | Text:
    """``altl validate``'s report of one file."""
    head = Text()
    head.append("ok ", style="bold green")
    head.append(f"{report.path} — {report.kind} {report.name!r}\n")
    for fact in report.facts:
        head.append(f"  {fact}\n")
    if not report.stack:
        return head
    t = LiteralTable(title=head, title_justify="left")
    for col in ("action", "object", "expected (x, z)", "settled (x, z)", "distance (std)"):
        t.add_column(col, no_wrap="x, z" in col)  # a point is read whole: the names wrap instead
    for s in report.stack:
        style = "yellow" if s.distance > 1.0 else ""
        t.add_row(s.label, s.object_text, f"({_point(s.expected, 2)})", f"({_point(s.settled, 2)})",
                  f"{s.distance:.2f}", style=style)
    if report.warnings:
        t.set_caption("\n".join(f"warning: {w}" for w in report.warnings), justify="left", style="yellow")
    return t


def render_show(task_name: str | None, scene: str | None, seed: int) -> Any:
    """``altl show``: the scene parked on the table, the goal stack, and the ground truth."""
    from rich.console import Group

    from altl.core.options import task_options
    from altl.core.rngs import make_rngs
    from altl.files.taskfile import load_task, resolve_task
    from altl.world.checks import canonical_objects
    from altl.world.scenes import default_scene, scene_objects
    from altl.world.table import Table

    task = load_task(resolve_task(task_name))
    name, objects = scene_objects(task, scene or default_scene(task), make_rngs(seed).scene,
                                  task_options(task).scene_objects)
    table = Table(task.domain, objects)
    for action, obj in zip(task.actions, canonical_objects(task), strict=True):
        table.place(obj, action.expectation.mean)
    t = LiteralTable(title=f"{task.name}: actions in execution order (bottom first)", title_justify="left")
    for col in ("#", "label", "criteria (ground truth)", "location mean (x, z) cm", "std (cm)"):
        t.add_column(col)
    for k, a in enumerate(task.actions):
        e = a.expectation
        t.add_row(str(k + 1), a.label, a.criteria.describe(task.domain), f"({e.mean[0]:g}, {e.mean[1]:g})",
                  f"({e.std[0]:g}, {e.std[1]:g})")
    heading = Text(f"The goal stack of {task.name} (scene {name!r} parked beside it):\n", style="bold")
    return Group(heading, draw_table(task.domain, table.tiles(), table.parked), t)


def learned_table(result: Any) -> LiteralTable:
    """What the robot knows at the end of a session, per action."""
    task, learner = result.config.task, result.learner
    t = LiteralTable(title="What the robot learned", title_justify="left")
    for col in ("#", "action", "criteria", "sure", "hypotheses left", "location mean (x, z) cm"):
        t.add_column(col)
    sure = learner.map_probabilities()
    for i, action in enumerate(task.actions):
        crit = learner.learned_criteria(i)
        space = learner.spaces[i]
        loc = learner.locations[i]
        if crit is not None:
            what = crit.describe(task.domain)
        else:
            what = " | ".join(h.describe(task.domain) for h in space.hypotheses(limit=4)) or "(no example yet)"
            if space.size > 4:
                what += " | …"
        mean = f"({_point(loc.mean, 1)})" if loc.n else "–"
        t.add_row(str(i + 1), action.label, what, percent(sure[i]) if crit is not None else "–", str(space.size), mean)
    return t
