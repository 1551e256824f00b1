"""The terminal teacher: a person at ``altl teach`` answering with rich prompts.

Answers are ``y``/``n``; ``?`` explains the question, ``u`` takes the last answer back, ``q`` ends
the session (it is saved). A demonstration is one line per action: a scene id (``3``) or a
description in the domain's words (``large green rectangle`` in the blocks), optionally ``@ X`` for
the x offset in cm. Without a terminal the same lines are read from stdin; at the end of input the
session is saved and stops.
"""

from __future__ import annotations

import os
import re
import time
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

from rich.console import Console
from rich.markup import escape
from rich.text import Text

from altl.cli import typed
from altl.cli.looks import name
from altl.cli.render import draw_table
from altl.cli.steps import PlaceRefused, clear_of_parked, parse_step, picked, step_help, written_like
from altl.core.domain import DemoStep, SceneObject, Task
from altl.core.stops import Stopped, check_stopped
from altl.errors import InputError
from altl.teachers import Answer, Demonstration, No, Question, Quit, TableSnapshot, Undo, Yes, reply

if TYPE_CHECKING:
    from altl.world.table import Placement, Table


_WORDS: dict[str, Answer] = {"y": Yes(), "yes": Yes(), "n": No(), "no": No(), "q": Quit("quit"), "quit": Quit("quit")}
_NOT_UTF8 = re.compile("[\udc80-\udcff]")  # a byte that is not UTF-8, read with errors="surrogateescape"
QUESTION_SHELF = 3  # rows of parked objects shown with a question; the demonstration steps show every row


class _Ended(Exception):  # noqa: N818 - a signal inside this module, turned into ``Quit`` at its edge
    """The person quit (``q``) or the input ended: ``args[0]`` says which."""


class TerminalTeacher:
    """Asks a person. ``read`` returns one line of input or raises ``EOFError``.

    Each yes/no answer carries ``seconds``: the time from the question shown (the table drawn, the
    question printed) to the answer read, help asked on the way included. ``clock`` gives the time
    in seconds (``time.monotonic`` unless a test passes its own; ``None``: answers read from a script,
    which are not timed); ``teacher_id`` names the person in a study and is recorded in the session.
    """

    kind = "terminal"

    def __init__(self, task: Task, scene: tuple[SceneObject, ...], console: Console,
                 read: Callable[[], str] | None = None, echo: bool = False, teacher_id: str | None = None,
                 clock: Callable[[], float] | None = time.monotonic) -> None:
        self.task = task
        self.teacher_id = teacher_id
        self.placed = 0  # the steps of the demonstration under way: not recorded until it is whole
        self.clock = clock
        self.scene = scene
        self.by_id = {o.id: o for o in scene}
        self.console = console
        self._read = read  # None: standard input
        self.echo = echo
        self.table: Table | None = None
        self.table_source: Callable[[], Table] | None = None  # the session's live table
        self._whose = "your demonstration"  # the caption of the drawings during a demonstration
        self.drawn = False  # whether a table was drawn yet (the command draws the first, empty one)
        self._demo_tiles: list[Any] = []  # the table as the latest demonstration left it
        self.why: str | None = None  # why the robot asks for the next demonstration, in its words

    # -- input -----------------------------------------------------------------------------------
    def _ask(self, prompt: str) -> str:
        while True:
            check_stopped()  # a Ctrl-C dropped while the robot worked ends the session before the next prompt
            if self._read is None and typed.discard_typed_ahead():  # an answer replies to a question seen
                self.console.print(typed.TYPED_AHEAD, style="yellow", highlight=False)
            try:  # a stop from the prompt on is told on a line of its own
                self.console.print(prompt, end="", markup=True, highlight=False)
                line = typed.typed_line(self._read)  # a Ctrl-C dropped while the prompt was printed ends it too
            except EOFError:
                self.console.print()
                raise _Ended("end of input") from None
            except typed.TooLong as e:
                self.console.print(f"\n  {e}", style="yellow", highlight=False)
                continue
            except (KeyboardInterrupt, Stopped):
                self.console.print()
                raise
            # Bytes not UTF-8 arrive as surrogate escapes (stdin is read so): named, asked again, never taken as words
            bad = _NOT_UTF8.search(line)
            if self.echo:
                shown = line.encode(errors="surrogateescape").decode(errors="replace") if bad else line
                self.console.print(shown, markup=False, highlight=False)
            if bad is None:
                return line.strip()
            self.console.print(f"  That is not UTF-8 text (byte 0x{ord(bad[0]) - 0xDC00:02x}); please type it again.",
                               style="yellow", highlight=False)

    def _yes_no(self, prompt: str, explain: str, allow_undo: bool = True, shown: float | None = None) -> Answer:
        """The person's answer; a yes/no timed from ``shown`` (default: now, the prompt)."""
        start = self._now() if shown is None else shown
        try:
            answer = self._read_yes_no(prompt, explain, allow_undo)
        except _Ended as e:
            return Quit(e.args[0])
        end = self._now()
        if isinstance(answer, (Yes, No)) and start is not None and end is not None:
            return reply(answer.value, round(end - start, 3))
        return answer

    def _now(self) -> float | None:
        return None if self.clock is None else self.clock()

    def _read_yes_no(self, prompt: str, explain: str, allow_undo: bool) -> Answer:
        while True:
            word = self._ask(typed.yes_no_prompt(prompt, allow_undo)).lower()
            said = _WORDS.get(word)
            if said is not None:
                return said
            if word in ("u", "undo") and allow_undo:
                return Undo()
            keys = typed.yes_no_help(allow_undo)
            if word in ("?", "h", "help"):
                self.console.print(escape(explain or "No more to say about this one."), style="cyan", highlight=False)
                self.console.print(keys, style="dim")
                continue
            if word in ("u", "undo"):  # a contradiction: its own n is the way back
                self.console.print("Here n takes the new one back.", style="yellow")
                continue
            self.console.print(f"Please answer y or n: {keys}.", style="yellow")

    # -- the protocol ------------------------------------------------------------------------------
    def show(self, table: Table, highlight: int | None = None, caption: str | None = None,
             parked_rows: int | None = None, legend: str | None = None, picking: bool = True,
             then: Sequence[str] = ()) -> None:
        """Draw ``table``; on a terminal, in the lines left above what is printed ``then`` (markup)."""
        self.drawn = True
        self.console.print(draw_table(self.task.domain, table.tiles(), table.parked, highlight=highlight,
                                      legend=legend, caption=caption or self._whose, columns=self.console.width,
                                      height=self.room(*then), parked_rows=parked_rows, picking=picking))

    def room(self, *then: str) -> int | None:
        """The lines a drawing may take so that the lines printed after it (``then``, markup) and it
        fit the terminal; ``None`` when the output is no terminal (``LINES`` set: as if it were one)."""
        if not (self.console.is_terminal or "LINES" in os.environ):
            return None
        options = self.console.options
        after = sum(len(self.console.render_lines(Text.from_markup(t), options, pad=False)) for t in then if t)
        return max(self.console.height - after, 1)

    def answer(self, question: Question) -> Answer:
        shown = self._now()  # the question is shown from here: the table first, then its words
        table = self.table_source() if self.table_source else self.table
        if table is not None:
            placed = question.kind == "location"
            tiles = table.tiles()
            # The robot asks over its own execution; the table it has not touched since your
            # demonstration is still yours.
            whose = "your demonstration" if tiles and tiles == self._demo_tiles else "the robot's execution"
            action = getattr(question, "action", None)
            if whose != "your demonstration" and not placed and action == len(tiles) < len(self.task.actions):
                # it executes the task bottom up, and stops to ask at the first step it is unsure of
                whose += f" so far (it stops to ask about {self.task.actions[action].label})"
        again = getattr(question, "again", None)
        prompt = f"[bold]{escape(question.text)}[/]"
        if table is not None:
            # a question names its object in words: a long shelf is summed up, not to scroll the stack away
            self.show(table, highlight=len(tiles) - 1 if placed else None, caption=whose, parked_rows=QUESTION_SHELF,
                      legend="here: the placement it asks about", picking=False,
                      then=(f"[yellow]{escape(again)}[/]" if again else "", typed.yes_no_prompt(prompt)))
        if again:
            self.console.print(f"[yellow]{escape(again)}[/]", highlight=False)
        return self._yes_no(prompt, question.explain + (typed.ASKED_AGAIN if again else ""), shown=shown)

    def confirm_contradiction(self, message: str) -> Answer:
        shown = self._now()
        said = f"[bold yellow]A contradiction:[/] {escape(self._name_action(message))}."
        table = self.table_source() if self.table_source else self.table
        if table is not None and self.drawn:  # drawn again, to leave room for the lines under it
            tiles = table.tiles()
            yours = bool(tiles) and tiles == self._demo_tiles  # the demonstration just given: as its last step
            self.show(table, highlight=len(tiles) - 1 if yours else None, picking=False,
                      legend=f"just placed for {self.task.actions[len(tiles) - 1].label}" if yours else None,
                      then=(said, typed.yes_no_prompt("Keep the new one?", False)))
        self.console.print(said, highlight=False)
        explain = ("y keeps the new one: the robot rebuilds what it knows of this action, trusting the "
                   "demonstrations most (a new demonstration over an earlier one it conflicts with), then the "
                   "newer answers, and drops what conflicts. n takes the new one back: a demonstration is asked "
                   "for again, an answer's question is asked again.")
        return self._yes_no("Keep the new one?", explain, allow_undo=False, shown=shown)

    def _name_action(self, message: str) -> str:
        """The learner's ``action N: …`` with the action's label in place of its number."""
        head, sep, rest = message.partition(": ")
        number = head.removeprefix("action ")
        if sep and number.isascii() and number.isdigit() and 1 <= int(number) <= len(self.task.actions):
            return f"for {self.task.actions[int(number) - 1].label}, {rest}"
        return message

    def demonstrate(self, table: Table, index: int) -> Demonstration | Quit:
        self.table = table
        try:
            return self._demonstrate(table, index)
        except _Ended as e:
            return Quit(e.args[0])

    def intro(self, index: int) -> str:
        """What the robot says (markup) as it asks for demonstration ``index`` (from 0)."""
        defaults = self.task.demonstrations[index] if index < len(self.task.demonstrations) else None
        offered = ("Enter takes the offered object in brackets: a parked one by its id, or a new one where marked "
                   "(new)" if defaults is not None else "The task file has no demonstration of its own to offer "
                   "for this one, so name every object")
        why = f". {escape(self.why)} One" if self.why else ": one"
        return (f"[bold]Please show me the whole task[/] (demonstration {index + 1}){why} object per action, "
                "bottom first — a scene id or a description, optionally '@ X' for the x offset in cm. "
                f"[dim]{offered}; u takes the last step back, ? explains, q quits.[/]")

    def step_prompt(self, index: int, i: int) -> str:
        """The prompt (markup) for step ``i`` (from 0) of demonstration ``index``, with the offered object."""
        defaults = self.task.demonstrations[index] if index < len(self.task.demonstrations) else None
        hint = ""
        if defaults is not None:
            obj, at = picked(self.scene, defaults[i].obj, first=True), defaults[i].at  # the one Enter takes
            text = name(self.task.domain, obj) + (f" @ {at[0]:g}" if at else "")
            hint = f" [dim]\\[{escape(text)}{'' if obj.id is not None else ' (new)'}][/]"
        return f"  {i + 1}/{len(self.task.actions)} {escape(self.task.actions[i].label)}{hint}: "

    def _demonstrate(self, table: Table, index: int) -> Demonstration:
        defaults = self.task.demonstrations[index] if index < len(self.task.demonstrations) else None
        if self.drawn:  # the table cleared for this one, with room for the request and the first step under it
            self.show(table, then=(self.intro(index), self.step_prompt(index, 0)))
        self.console.print(self.intro(index), highlight=False)
        self.why = None  # said once, for the demonstration it was asked for
        before = list(table.placements)  # whatever was on the table before this demonstration
        placements: list[Placement] = []
        snapshots: list[TableSnapshot] = []
        n = len(self.task.actions)
        while len(placements) < n:
            i = self.placed = len(placements)
            step = self._read_step(self.step_prompt(index, i), defaults[i] if defaults is not None else None)
            if step is None:  # take the last step back: rebuild the table without it
                if not placements:
                    self.console.print("  Nothing to take back in this demonstration yet.", style="yellow")
                    continue
                placements.pop()
                snapshots.pop()
                table.reset()
                for p in (*before, *placements):
                    table.place(p.obj, p.commanded)
                self.console.print(f"  Took back step {i}; {escape(self.task.actions[i - 1].label)} again.",
                                   style="cyan", highlight=False)
                self.show(table, caption="your demonstration so far", then=(self.step_prompt(index, i - 1),))
                continue
            obj, x = step
            placements.append(table.place(obj, (x, self.task.domain.surface_cm)))
            snapshots.append(TableSnapshot.of(table))
            self.show(table, highlight=len(table.tiles()) - 1, caption="your demonstration",
                      legend=f"just placed for {self.task.actions[i].label}",
                      then=(self.step_prompt(index, i + 1),) if i + 1 < n else ())
        self._demo_tiles, self.placed = table.tiles(), 0
        return Demonstration(table, tuple(placements), tuple(snapshots))

    def _read_step(self, prompt: str, default: DemoStep | None) -> tuple[SceneObject, float] | None:
        """One step's object and x offset, or ``None`` when the person takes the last step back.
        ``default``: the task file's step, which Enter takes as it is (its words may not parse alone:
        a value two attributes share)."""
        while True:
            line = self._ask(prompt)
            word = line.lower()
            if word in ("q", "quit"):
                raise _Ended("quit")
            if word in ("u", "undo"):
                return None
            if word in ("y", "yes", "n", "no") and not any(line in vs for _, vs in self.task.domain.attributes):
                offer = " (Enter takes the offered one)" if default is not None else ""  # an answer, in a step
                self.console.print(escape(f"  This is a step of a demonstration, not a question: name the object "
                                          f"you put down{offer}, or ? for help."), style="yellow", highlight=False)
                continue
            if word in ("?", "h", "help"):
                shelf = "; ".join(name(self.task.domain, obj) for obj in self.scene)
                self.console.print(escape(f"{step_help(*written_like(self.task, self.scene), default is not None)}"
                                          f"\nParked beside the stack: {shelf}."), style="cyan", highlight=False)
                continue
            parked = self.table.parked if self.table is not None else ()
            try:
                if not line and default is not None:  # the offered object, the parked one when one fits it
                    x = default.at[0] if default.at else 0.0
                    obj = picked(self.scene, default.obj, first=True)
                    clear_of_parked(self.task, parked, obj, x)
                    return obj, x
                return parse_step(self.task, self.by_id, line, parked)
            except InputError as e:  # a place refused says where it can go; other words get an example
                oid, example = written_like(self.task, self.scene)
                tries = f"'{oid}', '{example}' or '{example} @ 1.5'" if example else f"'{oid}' or '{oid} @ 1.5'"
                tries = "" if isinstance(e, PlaceRefused) else f" Try e.g. {tries}."
                self.console.print(escape(f"  {e.message}.{tries}"), style="yellow", highlight=False)
