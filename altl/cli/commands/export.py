"""``altl export``: recorded sessions (a user study's) as the tidy tables ``evaluate`` writes."""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from altl.cli.arguments import PlotOption, QueriesCsvOption, file_option, refuse_repeats
from altl.cli.output import counted, err, fail, say
from altl.cli.writable import check_outputs, identity, shown_target, table_target, writable_plot, write_plot
from altl.core.text import one_line
from altl.errors import AltlError, InputError

if TYPE_CHECKING:
    from rich.console import Console

    from altl.evaluation.studies import SessionRun


def export(
    session_files: Annotated[  # as typed: Path would write ./a.mcap as a.mcap
        list[str], typer.Argument(metavar="SESSION.mcap", help="Recorded session files (cut-off ones too), or "
                                   "folders of them (their *.mcap files, in name order).", show_default=False)
    ],
    csv_file: Annotated[Path | None, file_option(
        "--csv", "Write one row per session as CSV to FILE ('-' for stdout, where it goes when no other "
        "output is given).")] = None,
    queries_csv: QueriesCsvOption = None,
    plot: PlotOption = None,
) -> None:
    """Turn recorded sessions into the tables of altl evaluate --csv/--queries-csv, with who taught
    (teacher, teacher_id) and how long each answer took. Each file is replayed; a cut-off file gives
    what was recorded before the cut (and is said to be read only in part), a file that cannot be
    read or replayed is named and left out (exit 1). A file given twice is refused; a copy of a file
    given (the same bytes: another session's clock readings differ) is named and left out. --plot
    draws the sessions as altl evaluate --plot draws runs (those that did not run their course are
    left out of its panels and counted in its legend).
    """
    try:
        session_files = _in_folders(session_files)
        refuse_repeats([identity(f) for f in session_files], session_files, "SESSION.mcap")
        failed = _export([Path(f) for f in session_files], csv_file, queries_csv, plot)
    except AltlError as e:
        fail(e)
    if failed:
        raise typer.Exit(code=1)


def _export(paths: list[Path], csv_file: Path | None, queries_csv: Path | None, plot: Path | None) -> int:
    from altl.evaluation.figure_files import csv_path
    from altl.evaluation.studies import read_session_run
    from altl.evaluation.tables import write_run_tables

    if csv_file is None and queries_csv is None and plot is None:  # the sessions table, to be read or piped
        csv_file = Path("-")
    check_outputs({"--csv": csv_file, "--queries-csv": queries_csv, "--plot": plot,
                   "--plot's data": None if plot is None else csv_path(plot)}, pipes=("--csv", "--queries-csv"),
                  inputs=paths)
    if plot is not None:
        writable_plot(plot)
    runs_csv, questions_csv = table_target(csv_file, "--csv"), table_target(queries_csv, "--queries-csv")
    messages = err()
    read: list[SessionRun] = []
    failed, seen = 0, dict[str, Path]()
    for path in paths:
        digest = _digest(path)
        if digest in seen:  # a session's run gives other clock readings: the same bytes are a copy
            say(messages, "yellow", f"{path}: left out: the same bytes as {seen[digest]}, which is kept: one "
                "session, counted once")
            continue
        if digest is not None:
            seen[digest] = path
        try:
            session = read_session_run(path)
        except AltlError as e:
            failed += 1
            say(messages, "red", f"{path}: left out: {str(e).removeprefix(f'{path}: ')}")  # named once
            continue
        if not session.complete:
            say(messages, "yellow", f"{path}: read only in part: {session.note}")
        if session.newer:
            say(messages, "yellow", f"{path}: {session.newer}: its row holds what this version knows of; upgrade "
                "altl to export it in full")
        read.append(session)
    _same_condition(messages, read)
    write_run_tables([s.run for s in read], runs_csv, questions_csv, [s.times for s in read])
    n = counted(len(read), "session")
    if csv_file is not None:
        say(messages, "", f"wrote {n} to {shown_target(csv_file)}")
    if queries_csv is not None:
        say(messages, "", f"wrote the questions of {n} to {shown_target(queries_csv)}")
    if plot is not None and read:
        write_plot([s.run for s in read], plot)
    return failed


def _same_condition(messages: Console, sessions: list[SessionRun]) -> None:
    """A note for each session whose teacher taught another of them in the same condition: its row and
    the other's differ in nothing but the file (a session taught again after a stop, or an id given to
    two people?). Both rows stay: only the study knows which one counts."""
    from altl.evaluation.tables import RUN_KEYS

    first: dict[tuple[object, ...], SessionRun] = {}
    for session in sorted(sessions, key=lambda s: s.started):  # recorded first, whatever the file names
        run = session.run
        if not run.get("teacher_id"):
            continue
        key = tuple(run.get(k) for k in RUN_KEYS if k not in ("trial", "run"))
        if key in first:
            say(messages, "yellow", f"{run['session_file']}: recorded after {first[key].run['session_file']}, with "
                f"the same teacher_id ({one_line(str(run['teacher_id']))}) and condition (task, strategy, scene, seed "
                "and settings): both rows are kept; drop the one that does not count")
        else:
            first[key] = session


def _digest(path: Path) -> str | None:
    """The SHA-256 of the file at ``path``; ``None`` when it cannot be read (reading it says why)."""
    import hashlib

    digest = hashlib.sha256()
    try:
        with path.open("rb") as f:
            for chunk in iter(lambda: f.read(1 << 20), b""):
                digest.update(chunk)
        return digest.hexdigest()
    except (OSError, ValueError):
        return None


def _in_folders(given: list[str]) -> list[str]:
    """``given``, each folder in it replaced by its ``*.mcap`` files in name order (``InputError`` if none)."""
    files: list[str] = []
    for name in given:
        if not os.path.isdir(name):
            files.append(name)
            continue
        found = sorted(f for f in os.listdir(name) if f.endswith(".mcap"))
        if not found:
            raise InputError("a folder with no session files (*.mcap) in it", where=name)
        files += [os.path.join(name, f) for f in found]
    return files
