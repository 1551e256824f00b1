"""Fuzz the task and domain file loaders with seeded mutations of the bundled files.

Each case is the bundled sandwich task or blocks domain with a few cuts, insertions (YAML syntax, aliases,
huge numbers, control characters, long words), duplicated, swapped or deeply nested lines. Every load must
end in the file's domain and task, or in one ``InputError`` line under 1,000 characters, within 5 s.

    python benchmarks/fuzz_taskfiles.py --cases 10000 --seed 0
"""

from __future__ import annotations

import argparse
import tempfile
import time
from collections import Counter
from collections.abc import Callable
from pathlib import Path

import numpy as np

from altl.errors import AltlError, InputError
from altl.files.taskfile import bundled_tasks_dir, load_any, load_domain, load_task

SANDWICH = (bundled_tasks_dir() / "sandwich.yaml").read_text()
BLOCKS = (bundled_tasks_dir() / "domains" / "blocks.yaml").read_text()
BITS = ["", " ", "\n", "  ", "- ", ": ", "{", "}", "[", "]", ",", "#", "&a ", "*a", "&a [*a, *a, *a] ", "!!str ",
        "!!int ", "!!python/object ", "no", "~", "'", '"', "-1", "0", "1e308", "-1e999", ".nan", "9" * 400, "<<: ",
        "? ", "|", "\t", "%", "\x00", "\x85", "\ud800", "id: 1", "shape", "red", "at: [1, 2]", "object: x",
        "[" * 60, "x" * 2000, "options: {max_iterations: 1e3}", "thickness: 1e300", "std: [0, 0]"]
LIMIT_S, LIMIT_CHARS = 5.0, 1000


def mutate(text: str, rng: np.random.Generator) -> str:
    """``text`` with one to four cuts, insertions, line duplications or line swaps drawn from ``rng``."""
    for _ in range(int(rng.integers(1, 5))):
        kind, lines = int(rng.integers(4)), text.split("\n")
        i, j = int(rng.integers(len(text) + 1)), int(rng.integers(len(lines)))
        if kind == 0:
            text = text[:i] + text[i + int(rng.integers(31)):]
        elif kind == 1:
            text = text[:i] + BITS[int(rng.integers(len(BITS)))] + text[i:]
        elif kind == 2:
            text = "\n".join(lines[: j + 1] + lines[j:])
        else:
            k = int(rng.integers(len(lines)))
            lines[j], lines[k] = lines[k], lines[j]
            text = "\n".join(lines)
    return text


def check(path: Path, loads: tuple[Callable[[Path], object], ...]) -> tuple[str, float]:
    """The outcome of ``loads[0]`` on ``path`` (``ok`` or ``input error``) and the slowest load's seconds, after
    every load; anything else (an exception outside ``AltlError``, a long or multi-line message) raises."""
    outcomes: list[str] = []
    slowest = 0.0
    for load in loads:
        start = time.perf_counter()
        try:
            load(path)
        except InputError as error:
            message = str(error)
            if len(message) > LIMIT_CHARS or "\n" in message or not error.where:
                raise AssertionError(f"bad message from {load.__name__}: {message[:200]!r}") from None
            outcomes.append("input error")
        except AltlError as error:
            raise AssertionError(f"{load.__name__} raised {type(error).__name__}, not InputError") from error
        else:
            outcomes.append("ok")
        slowest = max(slowest, time.perf_counter() - start)
    if slowest > LIMIT_S:
        raise AssertionError(f"a load took {slowest:.1f} s")
    return outcomes[0], slowest


def run(cases: int, seed: int, folder: Path) -> tuple[Counter[str], float]:
    """Run ``cases`` mutated files (tasks and domains in turn) in ``folder``; the outcome counts, slowest s."""
    rng, counts, slowest = np.random.default_rng(seed), Counter[str](), 0.0
    (folder / "domains").mkdir(exist_ok=True)
    (folder / "domains" / "blocks.yaml").write_text(BLOCKS)
    for case in range(cases):
        base, name, loads = ((SANDWICH, "task.yaml", (load_task, load_any, load_domain)) if case % 2 == 0 else
                             (BLOCKS, "domain.yaml", (load_domain, load_any, load_task)))
        path = folder / name
        path.write_text(mutate(base, rng), encoding="utf-8", errors="surrogatepass")
        outcome, seconds = check(path, loads)
        counts[f"{name.removesuffix('.yaml')}: {outcome}"] += 1
        slowest = max(slowest, seconds)
    return counts, slowest


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=10_000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    start = time.perf_counter()
    with tempfile.TemporaryDirectory() as folder:
        counts, slowest = run(args.cases, args.seed, Path(folder))
    for outcome, n in sorted(counts.items()):
        print(f"{outcome:>20}: {n}")
    print(f"{args.cases} cases, none outside InputError; slowest load {slowest:.3f} s; "
          f"{time.perf_counter() - start:.0f} s in all")


if __name__ == "__main__":
    main()
