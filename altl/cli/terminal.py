"""The terminal teacher: a person at ``altl teach`` answering with rich prompts.

Answers are ``y``/``n``; ``?`` explains the question, ``u`` takes the last answer back, ``q`` ends
the session (it is saved). A demonstration is one line per action: a scene id (``3``) or a
description (``large green rectangle``), optionally ``@ X`` for the x offset in cm. Without a
terminal the same lines are read from stdin; at the end of input the session is saved and stops.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

from rich.console import Console
from rich.markup import escape

from altl.cli.render import draw_table
from altl.core.domain import SceneObject, Task
from altl.errors import InputError
from altl.teachers import Answer, Demonstration, No, Question, Quit, TableSnapshot, Undo, Yes

if TYPE_CHECKING:
    from altl.world.table import Placement, Table

HELP = "y = yes, n = no, ? = explain, u = undo the last answer, q = quit (the session is saved)"


class _Ended(Exception):  # noqa: N818 - a signal inside this module, turned into ``Quit`` at its edge
    """The person quit (``q``) or the input ended."""

    def __init__(self, reason: str) -> None:
        super().__init__(reason)
        self.reason = reason


class TerminalTeacher:
    """Asks a person. ``read`` returns one line of input or raises ``EOFError``."""

    kind = "terminal"

    def __init__(self, task: Task, scene: tuple[SceneObject, ...], console: Console,
                 read: Callable[[], str] | None = None, echo: bool = False) -> None:
        self.task = task
        self.scene = scene
        self.by_id = {o.id: o for o in scene}
        self.console = console
        self._read = read or input
        self.echo = echo
        self.table: Table | None = None
        self.table_source: Callable[[], Table] | None = None  # the session's live table

    # -- input -----------------------------------------------------------------------------------
    def _ask(self, prompt: str) -> str:
        self.console.print(prompt, end="", markup=True, highlight=False)
        try:
            line = self._read()
        except EOFError:
            self.console.print()
            raise _Ended("end of input") from None
        except KeyboardInterrupt:
            self.console.print()
            raise
        if self.echo:
            self.console.print(line, markup=False, highlight=False)
        return line.strip()

    def _yes_no(self, prompt: str, explain: str, allow_undo: bool = True) -> Answer:
        try:
            return self._read_yes_no(prompt, explain, allow_undo)
        except _Ended as e:
            return Quit(e.reason)

    def _read_yes_no(self, prompt: str, explain: str, allow_undo: bool) -> Answer:
        while True:
            word = self._ask(f"{prompt} [dim]\\[y/n/?/u/q][/] ").lower()
            if word in ("y", "yes"):
                return Yes()
            if word in ("n", "no"):
                return No()
            if word in ("q", "quit"):
                return Quit("quit")
            if word in ("u", "undo") and allow_undo:
                return Undo()
            if word in ("?", "h", "help"):
                self.console.print(explain or "No more to say about this one.", style="cyan", highlight=False)
                self.console.print(HELP, style="dim")
                continue
            self.console.print(f"Please answer y or n ({HELP}).", style="yellow")

    # -- the protocol ------------------------------------------------------------------------------
    def show(self, table: Table, highlight: int | None = None) -> None:
        self.console.print(draw_table(self.task.domain, table.tiles(), table.parked, highlight=highlight))

    def answer(self, question: Question) -> Answer:
        table = self.table_source() if self.table_source else self.table
        if table is not None:
            placed = question.kind == "location"
            self.show(table, highlight=len(table.tiles()) - 1 if placed else None)
        again = getattr(question, "again", None)
        if again:
            self.console.print(f"[yellow]{escape(again)}[/]", highlight=False)
        return self._yes_no(f"[bold]{escape(question.text)}[/]", question.explain)

    def confirm_contradiction(self, message: str) -> Answer:
        self.console.print(f"[bold yellow]That contradicts your earlier answers:[/] {message}", highlight=False)
        explain = ("y keeps this answer: the robot rebuilds what it knows of this action from the "
                   "demonstrations and drops the older answers that conflict. n takes it back.")
        return self._yes_no("Keep this answer?", explain, allow_undo=False)

    def demonstrate(self, table: Table, index: int) -> Demonstration | Quit:
        self.table = table
        try:
            return self._demonstrate(table, index)
        except _Ended as e:
            return Quit(e.reason)

    def _demonstrate(self, table: Table, index: int) -> Demonstration:
        defaults = self.task.demonstrations[index] if index < len(self.task.demonstrations) else None
        self.console.print(
            f"[bold]Please show me the whole task[/] (demonstration {index + 1}): one object per action, "
            "bottom first — a scene id or a description, optionally '@ X' for the x offset in cm.",
            highlight=False,
        )
        placements: list[Placement] = []
        snapshots: list[TableSnapshot] = []
        for i, action in enumerate(self.task.actions):
            default = None
            if defaults is not None:
                step = defaults[i]
                default = self.task.domain.describe(step.obj)
                if step.at is not None:
                    default += f" @ {step.at[0]:g}"
            obj, x = self._read_step(i, action.label, default)
            placements.append(table.place(obj, (x, self.task.domain.surface_cm)))
            snapshots.append(TableSnapshot.of(table))
            self.show(table, highlight=len(table.tiles()) - 1)
        return Demonstration(table, tuple(placements), tuple(snapshots))

    def _read_step(self, i: int, label: str, default: str | None) -> tuple[SceneObject, float]:
        hint = f" [dim]\\[{default}][/]" if default else ""
        while True:
            line = self._ask(f"  {i + 1}/{len(self.task.actions)} {label}{hint}: ")
            if line.lower() in ("q", "quit"):
                raise _Ended("quit")
            if not line and default:
                line = default
            try:
                return parse_step(self.task, self.by_id, line)
            except InputError as e:
                self.console.print(f"  {e.message}. Try e.g. '3', 'large green rectangle' or "
                                   "'large green rectangle @ 1.5'.", style="yellow", highlight=False)


def parse_step(task: Task, by_id: dict[int | None, SceneObject], line: str) -> tuple[SceneObject, float]:
    """``3``, ``large green rectangle`` or ``large green rectangle @ 1.5`` → (object, x in cm)."""
    text, _, at = line.partition("@")
    text = text.strip()
    if not text:
        raise InputError("no object given")
    x = 0.0
    if at.strip():
        try:
            x = float(at)
        except ValueError:
            raise InputError(f"{at.strip()!r} is not a number of cm") from None
        if abs(x) > 100:
            raise InputError(f"{x:g} cm is off the assembly spot (at most 100 cm either side)")
    if text.isdigit():
        obj = by_id.get(int(text))
        if obj is None:
            raise InputError(f"there is no object {text} on the table (ids: {', '.join(map(str, by_id))})")
        return obj, x
    return task.domain.parse_object(text), x
