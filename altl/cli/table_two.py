"""The paper's Table II for one run, as detailed as the width it is printed at allows."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from rich.console import Console, RenderableType

from altl.cli.fitting import AtWidth, Phrases, fit, fits
from altl.cli.output import LiteralTable, point

# (short headings and no Action column, compact placement), most detailed first
_LAYOUTS = ((False, False), (False, True), (True, True))


def _query(q: dict[str, Any] | None, compact: bool = False) -> Phrases:
    """A query as the phrases it wraps between: ``<Label, obj 4>`` is one, ``<Feature,``, ``obj 2,``
    and ``color: red>`` are three."""
    if q is None:
        return Phrases(["NONE"])
    if q["kind"] == "demo":
        return Phrases(["<Demo>"])
    ref = "obj " if compact else "Obj ID "
    if q["kind"] == "label":
        return Phrases([f"<Label, {ref}{q['object']}>"])
    obj = f"{ref}{q['object']}," if q["object"] is not None else ""
    return Phrases(["<Feature,", obj, f"{q['feature']}: {q['value']}>"])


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


def table_two(run: dict[str, Any], *, title: str | None = None, notes: Sequence[str] = ()) -> AtWidth:
    """The paper's Table II for one run: iteration, |V|, action, label, query, response, gain, and
    where the queried tile settled and whether the teacher accepted that place.

    The maximum gain is followed by how many queries tied for it. It is laid out when printed, in
    the most detailed of three forms whose every column fits the width whole (a query wraps only
    between its phrases, a placement or a gain not at all): the paper's headings; then the placement
    compact ("yes (-3,29)"); then short headings without the action number (the label names the
    action). Narrower still, the last columns move to a second table keyed by the iteration.
    ``notes`` (undos, contradictions, with their iteration) are listed under the table.
    """

    def build(console: Console, width: int) -> RenderableType:
        for compact, short_place in _LAYOUTS:
            table = _layout(run, title, notes, compact, short_place)
            if fits(console, table, width):
                break
        return fit(console, table, width)

    return AtWidth(build)


def _layout(run: dict[str, Any], title: str | None, notes: Sequence[str], compact: bool,
            short_place: bool) -> LiteralTable:
    t = LiteralTable(title=title or f"{run['task']} — {run['strategy']}{_settings(run)}, scene {run['scene']}, "
                     f"seed {run['seed']}, trial {run['trial']}")
    columns: list[tuple[str, dict[str, Any]]] = [
        ("Iter" if compact else "Iteration", {"no_wrap": True}),
        ("|V|", {"justify": "right", "min_width": 3}),
        *([] if compact else [("Action", {"no_wrap": True})]),
        ("Object" if compact else "Object label", {}),
        ("Query" if compact else "Query generated", {}),
        ("Ans" if compact else "Response", {}),
        ("Gain (ties)" if compact else "Max info gain", {"justify": "right", "no_wrap": True}),
        ("Placed" if short_place else "Placed: ok?", {"no_wrap": True}),  # a point is read whole
    ]
    for head, kw in columns:  # a heading is a name, never wrapped: a layout it does not fit in is not chosen
        t.add_column(Phrases([head]), **kw)

    def add(iteration: str, v: str, action: str, label: str, query: str | Phrases, answer: str, gain: str,
            placed: str) -> None:
        t.add_row(iteration, v, *([] if compact else [action]), label, query, answer, gain, placed)

    vs = run["version_space"]
    n_initial, labels = initial_demos(run), row_labels(run)
    for k in range(n_initial):
        add(f"Demo {k + 1}", str(vs[k]), "", "", "", "", "", "")
    for e, name in zip(run["trace"], labels, strict=True):
        q = e["query"]
        if q is not None and q["kind"] == "demo":
            conf = Phrases(["<Demo,", f"{'conf.' if compact else 'confidence'} {e['confidence']:.4f}>"])
            add(f"{name}*" if compact else f"{name} (asked)", str(e["V"]), "Task", "", conf,
                _yes_no(e["answer"]), "n/a", "")
            continue
        gain = "" if e["info_gain"] is None else f"{e['info_gain']:.{4 if compact else 6}f}"
        if e.get("n_best") and e["n_best"] > 1:
            gain += f" ({e['n_best']})"
        loc = e.get("location")
        loc_text = ""
        if loc:
            loc_text = (f"{_yes_no(loc['answer']).lower()} ({point(loc['settled'], 0, ',')})" if short_place
                        else f"({point(loc['settled'], 1)}) {_yes_no(loc['answer'])}")
        action = "" if e["action"] is None else f"Action {e['action'] + 1}"
        add(name, str(e["V"]), action, e["label"] or "", _query(q, compact), _yes_no(e["answer"]), gain, loc_text)
    caption = list(notes)
    if compact and any(e["query"] is not None and e["query"]["kind"] == "demo" for e in run["trace"]):
        caption.insert(0, "* asked for by the robot (a demonstration query)")
    if caption:
        t.set_caption("\n".join(caption))
    return t
