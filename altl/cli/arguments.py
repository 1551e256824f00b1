"""Command-line values shared by several commands: comma lists, noise levels, ``--set`` and file options."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from altl.core.limits import MAX_SEED
from altl.errors import InputError


def split_list(text: str, what: str) -> list[str]:
    """``a,b,c`` → ``["a", "b", "c"]``; an ``InputError`` naming ``what`` when nothing, an empty item
    (``0,,0.1``: a slip of the keyboard, not a value) or one value twice is given."""
    items = [s.strip() for s in text.split(",")]
    if not any(items):
        raise InputError("needs at least one value", field=what)
    if not all(items):
        raise InputError(f"an empty item in {text!r} (values are separated by single commas)", field=what)
    refuse_repeats(items, items, what)
    return items


def refuse_repeats(values: list[Any], given: list[str], what: str, names: list[str] | None = None) -> None:
    """An ``InputError`` naming ``what`` and the value when two of ``values`` are equal (``given``: how
    each was written; ``names``: how to name each, by default as first written): a value listed twice
    would run its runs twice, with the same seeds and trials."""
    seen: dict[Any, str] = {}
    for k, (value, text) in enumerate(zip(values, given, strict=True)):
        if value in seen:
            also = "" if seen[value] == text else f" (as {seen[value]} and {text})"
            raise InputError(f"{names[k] if names else seen[value]} is given twice{also}", field=what)
        seen[value] = text


def parse_probabilities(text: str, what: str, *, below: float = 1.0, closed: bool = True) -> list[float]:
    """Comma-separated probabilities in ``[0, below]`` (``[0, below)`` when not ``closed``)."""
    out = []
    items = split_list(text, what)
    for item in items:
        try:
            p = float(item)
        except ValueError:
            raise InputError(f"{item!r} is not a number", field=what) from None
        inside = 0.0 <= p <= below if closed else 0.0 <= p < below
        if not inside:
            bound = "]" if closed else ")"
            raise InputError(f"{p} is not a probability in [0, {below:g}{bound}", field=what)
        out.append(p)
    refuse_repeats(out, items, what)  # 0.1 and 0.10 are one noise level
    return out


def parse_noise(text: str) -> list[float]:
    """``--noise``: probabilities that the simulated teacher flips a yes/no answer."""
    return parse_probabilities(text, "--noise")


def teacher_error_option(more: str) -> Any:
    """``--teacher-error`` as evaluate and teach declare it: what ε does, then ``more``."""
    return typer.Option("--teacher-error", metavar="E", help="The teacher error rate ε the learner assumes (below "
                        "0.5): answers are weighed instead of trusted, a question may come back, and learning stops "
                        "when sure enough (stop_confidence). 0 is the paper's learner, which trusts every answer. "
                        + more)


def parse_teacher_errors(text: str, sets: dict[str, Any] | None = None) -> list[float]:
    """``--teacher-error``: one or more error rates ε in [0, 0.5). With ``sets`` (the parsed ``--set``s)
    holding ``teacher_error`` too, the two must say the same one rate: one silently winning over the
    other would run a learner the user did not ask for."""
    errors = parse_probabilities(text, "--teacher-error", below=0.5, closed=False)
    if sets is not None and "teacher_error" in sets and errors != [float(sets["teacher_error"])]:
        raise InputError(f"{text} disagrees with --set teacher_error={float(sets['teacher_error']):g}; give the "
                         "error rate once", field="--teacher-error")
    return errors


def count_option(low: int, high: int, help: str) -> Any:
    """A whole-number option from ``low`` to ``high``, shown as ``N`` and its range (Typer's own
    ``<int range>`` widens the help's type column until the descriptions are squeezed at 80 columns)."""
    return typer.Option(min=low, max=high, metavar="N", help=help)


def seed_option(help: str) -> Any:
    """``--seed``, from 0 to what a session file holds."""
    # The range in words, checked by a callback: as the digits an int range shows, 2^63 - 1 splits
    # across the lines of an 80-column help.
    return typer.Option(metavar="S", callback=_seed_in_range, help=f"{help} From 0 to 2^63-1.")


def _seed_in_range(value: int) -> int:
    if not 0 <= value <= MAX_SEED:
        raise typer.BadParameter(f"must be from 0 to 2^63-1, got {value}")
    return value


def parse_sets(items: list[str] | None) -> dict[str, Any]:
    """``--set name=value`` options: values read as in a task file (``[1.0, 0.5]``, ``true``)."""
    from altl.core.options import Options
    from altl.files.yamlnodes import plain_value

    out: dict[str, Any] = {}
    for item in items or []:
        name, _, raw = item.partition("=")
        if not _ or not name.strip():
            raise InputError(f"expected NAME=VALUE, got {item!r}", field="--set")
        out[name.strip()] = plain_value(raw, f"--set {name.strip()}")
    try:
        Options().with_overrides(out)  # validate now: one clear message before any work
    except InputError as e:  # named as the user wrote it, not as a task file's options
        raise InputError(e.message, field=f"--set {(e.field or '').removeprefix('options.')}") from None
    return out


SetOption = Annotated[
    list[str] | None,
    typer.Option(
        "--set",
        metavar="NAME=VALUE",
        help="Override a learner/teacher option, e.g. --set confidence_threshold=0.6 "
        "(see docs/options.md). Repeatable.",
    ),
]


def file_option(flag: str | None, help: str, metavar: str = "FILE") -> Any:
    """An option naming a file (or, with ``metavar="DIR"``, a folder) to write; ``flag`` ``None``:
    the option is named after its parameter."""
    return typer.Option(*([flag] if flag else []), metavar=metavar, help=help)


PlotOption = Annotated[Path | None, file_option(
    "--plot", "Plot |V| against answers (and correctness against noise) as PNG, SVG, PDF (any format "
    "matplotlib writes) by the file name, with the data beside it as CSV; needs the extra altl\\[plot].")]

QueriesCsvOption = Annotated[Path | None, file_option(
    "--queries-csv", "Write one row per question as CSV to FILE ('-' for stdout).")]
