"""The ``altl`` command line. Parse, build a config, call the library, map errors to exit codes.

stdout carries results; progress and messages go to stderr. Exit status: 0 success, 1 a run failed
or a replay diverged (or altl itself failed), 2 bad usage or an invalid input file.
"""

from __future__ import annotations

import contextlib
import errno
import os
import sys
import traceback
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Annotated, Any

import typer
from typer.core import TyperGroup, TyperOption

from altl.cli.commands.evaluate import evaluate
from altl.cli.commands.export import export
from altl.cli.commands.files import show, validate
from altl.cli.commands.replay import recover, replay
from altl.cli.commands.teach import teach
from altl.cli.help_names import NamedHelp
from altl.cli.output import BROKEN_PIPE, DEBUG_ENV, debugging, err, error_line, say, silence_stdout
from altl.cli.plugins import warn_shadowed_plugins
from altl.cli.streams import prepared
from altl.cli.writable import cwd_exists
from altl.core.stops import Stopped, check_stopped
from altl.core.version import __version__

# Click's exceptions, wherever this Typer takes Click from (recent Typers carry their own copy).
_CLICK = sys.modules[typer.BadParameter.__module__]
_HELP_ALONE = getattr(_CLICK, "NoArgsIsHelpError", ())  # plain ``altl``: its help (Click ≥ 8.2)


@contextmanager
def _usage_in_one_line(parent: Any = None) -> Iterator[None]:
    """A usage error (an unknown option, a missing or malformed value) printed as the one ``altl: error:``
    line every other error is, naming the help to read, instead of Click's usage line and box; exit 2.
    ``parent``: the root's context, which names the command when Click's parser gives none."""
    try:
        yield
    except _HELP_ALONE:
        raise
    except _CLICK.UsageError as e:
        hint = e.param_hint if isinstance(getattr(e, "param_hint", None), str) else None
        named = isinstance(e, _CLICK.BadParameter) and not isinstance(e, _CLICK.MissingParameter) and (hint or e.param)
        message = _lower(e.message) if named else _lower(e.format_message()).rstrip(".")
        if named:
            message = f"{hint or e.param.opts[0]}: {message}"
        path = ""
        if e.ctx is not None:
            path = e.ctx.command_path
        elif parent is not None:  # the parser's own errors (a value missing) carry no context
            path = " ".join(p for p in (parent.command_path, parent.invoked_subcommand) if p)
        # after Click's question ("Did you mean 'evaluate'?") a sentence of its own, else a clause
        where = "" if not path else f" See '{path} --help'." if message.endswith("?") else f"; see '{path} --help'"
        err().print(error_line(message + where), highlight=False, soft_wrap=True)
        raise typer.Exit(code=e.exit_code) from None


def _lower(text: str) -> str:
    """``text`` with a capital first letter made small, as altl's messages start (not one of ``OK``, ``CLI``)."""
    return text[0].lower() + text[1:] if text[1:2].islower() else text


class _Commands(TyperGroup):
    """altl's commands, whose usage errors read like every other altl error."""

    def make_context(self, *args: Any, **kwargs: Any) -> Any:
        with _usage_in_one_line():
            return super().make_context(*args, **kwargs)

    def invoke(self, ctx: Any) -> Any:
        with _usage_in_one_line(ctx):
            return super().invoke(ctx)


app = typer.Typer(
    name="altl",
    cls=_Commands,
    help="Active task learning: teach a robot a pick-and-place task; it asks the most informative "
    "questions it can (Bullard & Thomaz).",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
)

def _flag_type(self: TyperOption, ctx: Any) -> str | None:
    """A flag takes no value, so its help shows no type (Typer writes ``<bool>`` for every flag,
    --help and --install-completion included)."""
    return None if self.is_flag else _typed(self, ctx)


_typed = TyperOption.display_type_rich
TyperOption.display_type_rich = _flag_type  # type: ignore[method-assign]


def _version(value: bool) -> None:
    if value:
        print(f"altl {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    ctx: typer.Context,
    version: Annotated[
        bool, typer.Option("--version", metavar="", callback=_version, is_eager=True, help="Print the version.")
    ] = False,
    debug: Annotated[
        bool, typer.Option("--debug", metavar="",
                           help="On an internal error (or a plug-in's mistake), print the full traceback.")
    ] = False,
) -> None:
    """altl — active task learning."""
    if debug:
        os.environ[DEBUG_ENV] = "1"
    warn_shadowed_plugins(ctx.invoked_subcommand)


def _paragraphs(doc: str | None) -> str:
    """A docstring as help text: the lines of each paragraph joined, so the help reflows them."""
    parts = [" ".join(line.strip() for line in p.splitlines()) for p in (doc or "").strip().split("\n\n")]
    return "\n\n".join(p for p in parts if p)


def _command(function: Callable[..., Any]) -> None:
    app.command(cls=NamedHelp, help=_paragraphs(function.__doc__))(function)


for _f in (evaluate, validate, show, teach, replay, recover, export):
    _command(_f)


def _file_id(file: int | str) -> tuple[int, int] | None:
    """The device and inode of an open file descriptor or a path, or ``None`` if there is none."""
    try:
        found = os.fstat(file) if isinstance(file, int) else os.stat(file)
    except OSError:
        return None
    return found.st_dev, found.st_ino


def _refused(e: OSError) -> str:
    """What the system refused, in words: a write, or what no write explains (a folder deleted from
    under altl, too few file descriptors to start the workers)."""
    if e.filename is None and e.errno == errno.ENOENT and not cwd_exists():
        return "the current folder no longer exists (it was deleted or moved): change to one that does"
    if e.errno == errno.EMFILE:
        return f"too many open files for the limit of this process ({e.strerror}; ulimit -n raises it)"
    return f"{f'{e.filename}: ' if e.filename else ''}cannot write: {e.strerror or e}"


def _unwritten(stop: BaseException, why: str) -> None:
    """Which output a stop came in the middle of writing (``replacing`` names it): it is left as it was."""
    path = getattr(stop, "unwritten", None)
    if path is not None:
        say(err(), "", f"{why} while writing {path}: it is left as it was, and the outputs after it are not written")


def _flushed() -> None:
    """Standard output written to its end before a command's success is its exit status: what is
    still buffered may meet a full disk, a file-size limit or a reader gone (then the exit is quiet,
    with SIGPIPE's code). What is left is dropped, so that Python's own last flush finds nothing."""
    try:
        sys.stdout.flush()
    except OSError as e:
        silence_stdout()
        if isinstance(e, BrokenPipeError):
            sys.exit(BROKEN_PIPE)
        err().print(error_line(_refused(e)), highlight=False, soft_wrap=True)
        sys.exit(1)


def main() -> None:
    """The console-script entry point: a bug prints one line (the traceback with --debug), exit 1."""
    prepared()
    if sys.stdout is None:  # started with stdout closed (>&-): results would vanish, or crash on the first print
        err().print(error_line("standard output is closed; results are written there (reopen it, or redirect it "
                               "to a file)"), highlight=False, soft_wrap=True)
        sys.exit(2)
    stdout = _file_id(1)
    try:
        check_stopped()  # a stop Python dropped while the command line was imported (altl.__main__)
        app()
    except KeyboardInterrupt as e:  # before a command took charge of it: nothing to finish
        _unwritten(e, "interrupted")
        sys.exit(130)
    except Stopped as e:
        _unwritten(e, e.why)
        sys.exit(e.exit_code)
    except SystemExit as e:
        # A reader that stopped reading (| head): Click swallows the broken pipe, wraps stdout so
        # that nothing more is written, and exits 1, the code of a failed run; the console that
        # prints the help points stdout at /dev/null, and exits 1 too. End quietly with the shell's
        # code for SIGPIPE instead, as a Unix tool ends (our consoles do the same). SIGPIPE itself
        # stays ignored: its default would also end altl when a worker dies with a pipe open.
        silenced = _file_id(1) != stdout and _file_id(1) == _file_id(os.devnull)
        if e.code == 1 and (type(sys.stdout).__name__ == "PacifyFlushWrapper" or silenced):
            sys.exit(BROKEN_PIPE)
        if e.code in (0, None):
            _flushed()
        else:  # the command said what failed: what stdout still holds must not fail again at exit
            with contextlib.suppress(OSError):
                sys.stdout.flush()
            silence_stdout()
        raise
    except OSError as e:  # the system refused (a full disk, a closed pipe): no bug, and nothing to debug
        err().print(error_line(_refused(e)), highlight=False, soft_wrap=True)
        if e.filename == "standard output":  # what is still buffered for it would only fail again at exit
            silence_stdout()
        sys.exit(1)
    except Exception as e:  # not an input error: those are handled by each command
        if debugging():
            traceback.print_exc()
        else:
            err().print(error_line(f"internal error ({type(e).__name__}: {e}); run again with "
                                   "--debug after 'altl' for the traceback"),
                        highlight=False, soft_wrap=True)
        sys.exit(1)


if __name__ == "__main__":  # pragma: no cover
    main()
