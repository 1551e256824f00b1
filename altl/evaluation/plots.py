"""Figures of an evaluation (matplotlib, the optional ``plot`` extra).

- ``|V|`` against teacher answers, per strategy: the mean over runs and the 10–90 % band, one panel
  per task;
- when several noise levels ran, the share of runs whose learned criteria are correct against the
  noise, one line per (strategy, recovery rule).
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from altl.errors import AltlError


def _curve(run: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    """(criteria answers given, |V|) after each criteria answer, from |V| when the questions start.

    Demonstration queries are left out: the curve starts where the questions start.
    """
    asked = [e for e in run["trace"] if e["query"] is not None and e["query"]["kind"] != "demo"]
    start = next((e["V"] for e in run["trace"] if e["query"] is None or e["query"]["kind"] != "demo"),
                 run["version_space"][-1])
    sizes = [start] + [e["V_after"] for e in asked]
    return np.arange(len(sizes), dtype=float), np.array(sizes, dtype=float)


def plot_runs(runs: Sequence[dict[str, Any]], path: Path) -> None:
    """Write the figure for ``runs`` to ``path`` (PNG, or any format matplotlib knows)."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise AltlError("--plot needs matplotlib: python -m pip install 'altl[plot]'") from None
    tasks = sorted({r["task"] for r in runs})
    noises = sorted({r["noise"] for r in runs})
    n_panels = len(tasks) + (1 if len(noises) > 1 else 0)
    fig, axes = plt.subplots(1, n_panels, figsize=(5.2 * n_panels, 4.2), squeeze=False)
    for ax, task in zip(axes[0], tasks, strict=False):
        by_strategy: dict[str, list] = defaultdict(list)
        demos: dict[str, list[int]] = defaultdict(list)
        for r in runs:
            if r["task"] == task and r["noise"] == noises[0]:
                by_strategy[r["strategy"]].append(_curve(r))
                demos[r["strategy"]].append(r["demos"] + r["queries"]["demo"])
        for strategy, curves in sorted(by_strategy.items()):
            top = int(max(a.max() for a, _ in curves if a.size)) if any(a.size for a, _ in curves) else 0
            grid = np.arange(top + 1)
            # |V| after k answers: the size at the last iteration that started with ≤ k answers given.
            ys = np.array([[v[np.searchsorted(a, k, side="right") - 1] if a.size else np.nan for k in grid]
                           for a, v in curves])
            mean = np.nanmean(ys, axis=0)
            lo, hi = np.nanpercentile(ys, 10, axis=0), np.nanpercentile(ys, 90, axis=0)
            label = f"{strategy} (n={len(curves)})"
            if top == 0:
                label += f": no questions, after {np.mean(demos[strategy]):.0f} demonstrations"
            line = ax.step(grid, mean, where="post", label=label, marker="o" if top == 0 else None)[0]
            ax.fill_between(grid, lo, hi, step="post", alpha=0.10, color=line.get_color())
        ax.set_yscale("log")
        ax.set_title(f"{task}: hypotheses left" + (f" (noise {noises[0]:g})" if noises[0] else ""))
        ax.set_xlabel("criteria answers (label + feature); band: 10–90 % of runs")
        ax.set_ylabel("|V| (sum over actions)")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    if len(noises) > 1:
        ax = axes[0][-1]
        groups: dict[tuple, dict[float, list[bool]]] = defaultdict(lambda: defaultdict(list))
        for r in runs:
            key = (r["task"], r["strategy"], r["recovery"] if r["noise"] > 0 else None)
            groups[key][r["noise"]].append(r["correct"])
        recoveries = sorted({k[2] for k in groups if k[2] is not None})
        styles = ["-", "--", ":", "-."]
        for t_index, task in enumerate(tasks):
            for strategy in sorted({k[1] for k in groups if k[0] == task}):
                for rec in recoveries:
                    clean = groups.get((task, strategy, None), {})
                    noisy = groups.get((task, strategy, rec), {})
                    xs = sorted(set(clean) | set(noisy))
                    ys = [np.mean((clean if x == 0 else noisy)[x]) for x in xs]
                    ax.plot(xs, ys, marker="o", linestyle=styles[t_index % len(styles)],
                            label=f"{task}, {strategy}, {rec}")
        ax.set_title("learned criteria correct vs. answer noise")
        ax.set_xlabel("probability a yes/no answer is flipped")
        ax.set_ylabel("share of runs correct")
        ax.set_ylim(-0.02, 1.02)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
