"""Figures of an evaluation (matplotlib, the optional ``plot`` extra), and the data behind them.

- ``|V|`` against criteria answers, per strategy: the mean over runs with its 95 % interval (Student's
  t, cut at one hypothesis per action, below which |V| cannot go) as error bars and the 10–90 % band of
  the runs (which the mean can lie above, when a few runs lag far behind), one panel per task, each
  curve in a line style of its own (curves can coincide), with a dotted line at the
  runs' mean ``min_answers`` (the fewest truthful answers that could have isolated the true criteria;
  its CSV row has the mean answers as ``y`` and the 10 and 90 % points of each run's
  ``answers / min_answers`` as ``low`` and ``high``);
- when several conditions ran (answer noise, assumed teacher error), the share of runs whose learned
  criteria are correct against the noise, with 95 % Wilson intervals and the number of runs, one line
  per (task, strategy, recovery rule, assumed error).

The format follows the file name (``.png``, ``.svg``, ``.pdf``); the numbers drawn are written beside
the figure as CSV (``fig.png`` → ``fig.csv``), one row per plotted point: ``low``/``high`` is the band
drawn (10–90 % of runs, or the Wilson interval of a share), ``ci_low``/``ci_high`` the 95 % interval
of the plotted value (empty under two runs, where it is undefined), ``n`` the number of runs behind it,
``stopped`` the runs of the same condition left out because the teacher stopped them (as in the summary).
"""

from __future__ import annotations

import csv
import re
import warnings
from collections import defaultdict
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from altl.errors import InputError
from altl.evaluation.figure_files import CSV_COLUMNS, Plotted, check_own_data, check_plot_file, csv_path, load_pyplot
from altl.evaluation.intervals import wilson
from altl.evaluation.summary import stopped
from altl.files.replacing import replacing

__all__ = ["CSV_COLUMNS", "Plotted", "check_plot_file", "csv_path", "load_pyplot", "plot_runs", "runs_figure"]
# Runs the teacher (or a signal) ended are left out of both panels, as of the summary's figures, and
# counted: by (task, strategy, recovery, noise, assumed error).
Halted = dict[tuple[str, str, str, float, float], int]
_HATCHES = ("////", "\\\\\\\\", "....", "xxxx", "oo", "++")
_LINES = ("-", "--", "-.", (0, (5, 1, 1, 1, 1, 1)))  # not ":", the dotted min_answers line


def _curve(run: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    """(criteria answers given, |V|) after each criteria answer, from |V| when the questions start.

    Demonstration queries are left out: the curve starts where the questions start.
    """
    asked = [e for e in run["trace"] if e["query"] is not None and e["query"]["kind"] != "demo"]
    start = next((e["V"] for e in run["trace"] if e["query"] is None or e["query"]["kind"] != "demo"),
                 run["version_space"][-1])
    sizes = [start] + [e["V_after"] for e in asked]
    return np.arange(len(sizes), dtype=float), np.array(sizes, dtype=float)


def mean_interval(values: np.ndarray, floor: float = -np.inf) -> tuple[float, float]:
    """The 95 % interval of the mean of ``values`` (Student's t; NaN left out), cut at ``floor``, the least
    value the quantity can take: its mean cannot lie below it, so the cut interval holds the mean
    whenever the whole one does. Under two values it is undefined (the sd needs n − 1 ≥ 1): NaN, an
    empty cell in the CSV and no bar in the figure."""
    from scipy.stats import t

    v = values[~np.isnan(values)]
    if v.size < 2:
        return float("nan"), float("nan")
    half = float(t.ppf(0.975, v.size - 1) * v.std(ddof=1) / np.sqrt(v.size))
    return max(float(v.mean()) - half, floor), float(v.mean()) + half


def _plain_log_ticks(ax: Any) -> None:
    """Log-scale ticks written as plain numbers (30, not 3×10^1)."""
    from matplotlib.ticker import FixedLocator, FuncFormatter, LogLocator, NullFormatter

    low, high = ax.get_ylim()
    if low > 0 and high / low < 5:  # a narrow range (2 to 4 hypotheses): the whole numbers in it
        step = max(1, int(high - low) // 8 + 1)
        ax.yaxis.set_major_locator(FixedLocator(list(range(int(np.ceil(low)), int(high) + 1, step))))
    else:
        ax.yaxis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    ax.yaxis.set_minor_formatter(NullFormatter())


def _answers_panel(ax: Any, runs: Sequence[dict[str, Any]], task: str, rows: list[tuple], halted: Halted) -> None:
    from matplotlib.ticker import MaxNLocator

    if not any(r["task"] == task for r in runs):
        ax.set_title(f"{task}: every run was stopped (by its teacher, a signal or an error)")
        return
    first = min((r["noise"], r.get("teacher_error", 0.0)) for r in runs if r["task"] == task)
    # one curve per (strategy, recovery rule): the rules' runs at one condition are not pooled
    by_strategy: dict[tuple[str, str], list] = defaultdict(list)
    demos: dict[tuple[str, str], list[int]] = defaultdict(list)
    fewest: dict[tuple[str, str], list[tuple[int, int]]] = defaultdict(list)  # (min_answers, answers) of each run
    for r in runs:
        if r["task"] == task and (r["noise"], r.get("teacher_error", 0.0)) == first:
            key = (r["strategy"], r["recovery"])
            by_strategy[key].append(_curve(r))
            demos[key].append(r["demos"] + r["queries"]["demo"])
            if r.get("min_answers"):
                fewest[key].append((r["min_answers"], r["queries"]["label"] + r["queries"]["feature"]))
    rules = {recovery for _, recovery in by_strategy}
    # |V| is at least one hypothesis per action: the least a run's curve, and so its mean, can be
    floor = float(min(len(r["learned"]) for r in runs if r["task"] == task))
    drawn: list[tuple[str, np.ndarray]] = []  # the curves so far, to name one that another hides
    spread = min(0.12, 0.6 / len(by_strategy))  # the bars of the curves side by side, not on top of each other
    for k, ((strategy, recovery), curves) in enumerate(sorted(by_strategy.items())):
        named = f"{strategy}, {recovery}" if len(rules) > 1 else strategy
        top = int(max((a.max() for a, _ in curves if a.size), default=0))
        grid = np.arange(top + 1)
        # |V| after k answers: the size at the last iteration that started with ≤ k answers given.
        ys = np.array([[v[np.searchsorted(a, x, side="right") - 1] if a.size else np.nan for x in grid]
                       for a, v in curves])
        mean = np.nanmean(ys, axis=0)
        lo, hi = np.nanpercentile(ys, 10, axis=0), np.nanpercentile(ys, 90, axis=0)
        left_out = halted.get((task, strategy, recovery, *first), 0)
        label = f"{named} (n={len(curves)}" + (f", {left_out} stopped left out)" if left_out else ")")
        if top == 0:
            label += f": no questions, {np.mean(demos[(strategy, recovery)]):.0f} demonstrations"
        same = next((other for other, seen in drawn if np.array_equal(seen, mean)), None)
        if same is not None:
            label += f", the same curve as {same}"
        drawn.append((named, mean))
        # each its own line style: a curve drawn over an equal one leaves the one below in sight
        line = ax.step(grid, mean, where="post", label=label, marker="o" if top == 0 else None,
                       linestyle=_LINES[k % len(_LINES)])[0]
        # Bands of several strategies overlap: each gets its own hatch and edge so they stay apart.
        ax.fill_between(grid, lo, hi, step="post", facecolor="none", edgecolor=line.get_color(),
                        hatch=_HATCHES[k % len(_HATCHES)], linewidth=0.0, alpha=0.45)
        ci = np.array([mean_interval(ys[:, x], floor) for x in grid]).reshape(-1, 2)
        yerr = np.nan_to_num(np.array([mean - ci[:, 0], ci[:, 1] - mean]), nan=0.0).clip(min=0.0)
        # Drawn mid-step (the value after x answers holds until the next answer), the last at its point.
        at = (np.minimum(grid + 0.5, top) if top else grid) + (k - (len(by_strategy) - 1) / 2) * spread
        ax.errorbar(at, mean, yerr=yerr, fmt="none", ecolor=line.get_color(), capsize=2, linewidth=0.8)
        for x, m, a, b, (c0, c1) in zip(grid, mean, lo, hi, ci, strict=True):
            rows.append(("hypotheses", task, strategy, recovery, first[0], first[1], x, m, a, b, len(curves),
                         *(("", "") if np.isnan(c0) else (c0, c1)), left_out))
        if fewest[(strategy, recovery)]:
            least, answers = np.array(fewest[(strategy, recovery)], dtype=float).T
            ax.axvline(least.mean(), color=line.get_color(), linestyle=":", linewidth=1.2)
            ratio = answers / least
            rows.append(("min_answers", task, strategy, recovery, first[0], first[1], least.mean(), answers.mean(),
                         np.percentile(ratio, 10), np.percentile(ratio, 90), len(least), "", "", left_out))
    ax.set_yscale("log")
    _plain_log_ticks(ax)
    # The curves are of one cell of the grid, its lowest: the title says which, when it is not plain.
    cells = {(r["noise"], r.get("teacher_error", 0.0)) for r in runs if r["task"] == task}
    shown = [f"noise {first[0]:g}"] * bool(first[0] or len(cells) > 1) + [f"ε {first[1]:g}"] * bool(
        first[1] or len({e for _, e in cells}) > 1)
    noise_note = f" ({', '.join(shown)}{' only' if len(cells) > 1 else ''})" if shown else ""
    ax.set_title(f"{task}: hypotheses left{noise_note}")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))  # answers are whole numbers
    # in lines that fit the panel's width: side by side, one long line ran into the next panel's
    ax.set_xlabel("criteria answers (label + feature)\nline: mean, bars: its 95 % interval\n"
                  "hatched band: 10–90 % of runs; dotted: mean min_answers")
    ax.set_ylabel("|V| (sum over actions)")
    ax.grid(alpha=0.3, which="major")
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.33), ncol=1, frameon=False)


def _correct_panel(ax: Any, runs: Sequence[dict[str, Any]], rows: list[tuple], halted: Halted,
                   noises: list[float]) -> None:
    # Every recovery rule ran at every noise level, without noise too: each line holds its own runs.
    # At one noise level (a person's sessions: altl flips none) the conditions are the assumed errors.
    by_error = len(noises) == 1
    groups: dict[tuple, dict[float, list[bool]]] = defaultdict(lambda: defaultdict(list))
    for r in runs:
        noise, eps = r["noise"], r.get("teacher_error", 0.0)
        groups[(r["task"], r["strategy"], r["recovery"], noise if by_error else eps)][eps if by_error else noise] \
            .append(bool(r["correct"]))
    tasks = sorted({k[0] for k in groups})
    lines = sorted(groups)
    styles = ["-", "--", ":", "-."]
    xs_all = sorted({x for by_x in groups.values() for x in by_x})
    dodge = 0.006 * ((xs_all[-1] - xs_all[0]) if xs_all and xs_all[-1] > xs_all[0] else 1.0)  # bars side by side

    def condition(fixed: float, x: float) -> tuple[float, float]:
        return (fixed, x) if by_error else (x, fixed)  # (noise, assumed error)

    for k, (task, strategy, recovery, fixed) in enumerate(lines):
        by_x = groups[(task, strategy, recovery, fixed)]
        xs = sorted(by_x)
        ns = [len(by_x[x]) for x in xs]
        ys = [sum(by_x[x]) / n for x, n in zip(xs, ns, strict=True)]
        bounds = [wilson(sum(by_x[x]), n) for x, n in zip(xs, ns, strict=True)]
        err = np.array([[y - lo for y, (lo, _) in zip(ys, bounds, strict=True)],
                        [hi - y for y, (_, hi) in zip(ys, bounds, strict=True)]]).clip(min=0.0)
        n_text = f"n={ns[0]}" if len(set(ns)) == 1 else f"n={min(ns)}–{max(ns)}"
        left_out = [halted.get((task, strategy, recovery, *condition(fixed, x)), 0) for x in xs]
        n_text += f", {sum(left_out)} stopped left out" if any(left_out) else ""
        # (no noise: none named, as for a person's sessions, whose mistakes altl does not know)
        label = f"{task}, {strategy}, {recovery}" + (f", noise {fixed:g}" * bool(fixed) if by_error else
                                                     f", assumed error {fixed:g}")
        shift = (k - (len(lines) - 1) / 2) * dodge
        ax.errorbar([x + shift for x in xs], ys, yerr=err, marker="o", capsize=3,
                    linestyle=styles[tasks.index(task) % 4], label=f"{label} ({n_text})")
        for x, y, (lo, hi), n, out in zip(xs, ys, bounds, ns, left_out, strict=True):
            rows.append(("correct", task, strategy, recovery, *condition(fixed, x), x, y, lo, hi, n, lo, hi, out))
    for (task, strategy, recovery, noise, eps), out in sorted(halted.items()):  # a point of stopped runs alone
        if (eps if by_error else noise) not in groups.get((task, strategy, recovery, noise if by_error else eps), {}):
            ax.plot([], [], marker="o", linestyle="none", label=f"{task}, {strategy}, {recovery}, assumed error "
                    f"{eps:g} (noise {noise:g}: n=0, {out} stopped left out)")
    if by_error:
        ax.set_title("learned criteria correct vs. assumed teacher error")
        ax.set_xlabel("the teacher error the learner assumes (ε)\nbars: 95 % Wilson intervals")
    else:
        ax.set_title("learned criteria correct vs. answer noise")
        ax.set_xlabel("probability a yes/no answer is flipped\nbars: 95 % Wilson intervals")
    ax.set_ylabel("share of runs correct")
    ax.set_ylim(-0.02, 1.02)
    if len(xs_all) == 1:  # its one tick, not ticks of ±0.006 around it (the bars' dodge)
        ax.set_xticks(xs_all)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.33), ncol=1, frameon=False)


def plot_runs(runs: Sequence[dict[str, Any]], path: Path) -> Plotted:
    """Write the figure for ``runs`` to ``path`` and its data beside it (``OutputError`` if either cannot be)."""
    check_plot_file(path)  # a suffix matplotlib does not write: an InputError
    if not runs:
        raise InputError("no runs to plot")
    plt = load_pyplot()
    data = csv_path(path)
    check_own_data(data)
    # the figure and its data are both written, then both put in place: a failure leaves the earlier pair
    with replacing(path) as figure, replacing(data) as table, warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")  # matplotlib warns of each missing glyph, as it lays out
        fig, rows = runs_figure(runs)
        try:
            fig.savefig(figure, dpi=120, bbox_inches="tight")
        finally:
            plt.close(fig)
        with open(table, "w", newline="", encoding="utf-8", errors="backslashreplace") as f:
            csv.writer(f).writerows([CSV_COLUMNS, *rows])
    glyphs = [(w, re.match(r"Glyph (\d+) .*missing from font", str(w.message))) for w in caught]
    for w, glyph in glyphs:
        if glyph is None:  # any other warning is shown as it would have been
            warnings.showwarning(w.message, w.category, w.filename, w.lineno)
    missing = "".join(dict.fromkeys(chr(int(g[1])) for _, g in glyphs if g))
    return Plotted(data, missing)


def runs_figure(runs: Sequence[dict[str, Any]]) -> tuple[Any, list[tuple]]:
    """The figure for ``runs`` (a panel per task, and one across noise levels when there are
    several), laid out, with the rows of the data behind it (``CSV_COLUMNS``). Runs the teacher stopped
    (``summary.stopped``) are left out of the panels, and counted in the legend and the ``stopped`` column."""
    plt = load_pyplot()
    halted: Halted = defaultdict(int)
    for r in runs:
        if stopped(r):
            halted[(r["task"], r["strategy"], r["recovery"], r["noise"], r.get("teacher_error", 0.0))] += 1
    noises = sorted({r["noise"] for r in runs})
    tasks = sorted({r["task"] for r in runs})
    conditions = {(r["noise"], r.get("teacher_error", 0.0), r["recovery"]) for r in runs}
    several = len({c[:2] for c in conditions}) > 1
    n_panels = len(tasks) + (1 if several else 0)
    n_lines = len({(r["task"], r["strategy"], r["recovery"], r.get("teacher_error", 0.0)) for r in runs})
    # Two panels a row at most, so that the figure keeps a page's proportions however many tasks it has.
    cols = min(2, n_panels)
    grid = plt.subplots(-(-n_panels // cols), cols, figsize=(5.6 * cols, (4.6 + 0.16 * n_lines) * -(-n_panels // cols)),
                        squeeze=False, layout="constrained")
    fig, axes = grid[0], list(grid[1].flat)
    rows: list[tuple] = []
    finished = [r for r in runs if not stopped(r)]
    for ax, task in zip(axes, tasks, strict=False):
        _answers_panel(ax, finished, task, rows, halted)
    if several:
        _correct_panel(axes[n_panels - 1], finished, rows, halted, noises)
    for ax in axes[n_panels:]:
        ax.remove()
    return fig, rows
