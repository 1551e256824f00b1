"""``altl validate`` and ``altl show``: check a task or domain file, draw a task on the table."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from altl.cli.arguments import seed_option
from altl.cli.output import err, error_line, fail, out
from altl.errors import AltlError


def _path(name: str) -> Path:
    """A file as given, or a bundled task name (``sandwich``) when no such file exists."""
    from altl.files.bundled import is_path
    from altl.files.taskfile import resolve_task

    return Path(name) if name and is_path(Path(name), "any") else resolve_task(name)


def validate(
    files: Annotated[list[str], typer.Argument(help="Task or domain files, or bundled task names, to check.",
                                               show_default=False)],
) -> None:
    """Check task and domain files; for a task, also simulate its canonical stack and report where
    every action settles (a warning when an expectation mean is more than one std away).
    """
    from altl.cli.render import render_check
    from altl.files.sourcemarks import locate_in
    from altl.files.taskfile import load_any
    from altl.world.checks import check_loaded

    results, messages = out(), err()
    bad = 0
    for name in files:
        try:
            path = _path(name)
            report = check_loaded(path, load_any(path))
            for problem in report.problems:  # found on the table after loading: named at their line
                bad += 1
                messages.print(error_line(locate_in(path, problem)), highlight=False, soft_wrap=True)
            if not report.problems:
                results.print(render_check(report))
        except AltlError as e:
            bad += 1
            messages.print(error_line(e), highlight=False, soft_wrap=True)
    if bad:
        raise typer.Exit(code=2)


def show(
    task: Annotated[str | None, typer.Argument(help="Task file or bundled task name (default: sandwich).")] = None,
    scene: Annotated[str | None, typer.Option(help="Scene to put on the table ('random' draws one).")] = None,
    seed: Annotated[int, seed_option("Seed for a random scene.")] = 0,
) -> None:
    """Draw a task's scene and its goal stack in the terminal."""
    try:
        from altl.cli.render import render_show

        out().print(render_show(task, scene, seed))
    except AltlError as e:
        fail(e)
