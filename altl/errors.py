"""The one family of errors altl raises; only the command line (``altl.cli``) turns them into messages
and exit codes."""

from __future__ import annotations


class AltlError(Exception):
    """Base class: every error altl raises on purpose carries a message a user can act on."""

    exit_code = 1


class InputError(AltlError):
    """A task, domain or scene file (or a command-line value) is invalid.

    ``where`` is ``file:line:column`` when known, ``field`` the dotted path of the offending field.
    """

    exit_code = 2

    def __init__(self, message: str, *, where: str | None = None, field: str | None = None) -> None:
        self.message = message
        self.where = where
        self.field = field
        super().__init__(self.render())

    def render(self) -> str:
        parts = []
        if self.where:
            parts.append(self.where)
        if self.field:
            parts.append(self.field)
        parts.append(self.message)
        return ": ".join(parts)


class SessionFileError(AltlError):
    """A session file is not MCAP, is empty, or is corrupt beyond the part that can be read."""

    exit_code = 2


class ContradictionError(AltlError):
    """An answer or demonstration would empty a version space."""

    def __init__(self, message: str, *, action: int) -> None:
        self.action = action
        super().__init__(message)


class PluginError(AltlError):
    """A plug-in (an installed strategy or teacher) misbehaved while altl ran it: it raised, returned
    something it must not, or cannot be made. The message names the plug-in; ``raised``: the plug-in
    raised an exception, which is this one's ``__cause__`` (its traceback is the plug-in author's to
    read). Exit 1: the user's input is not what is wrong, the plug-in is.
    """

    exit_code = 1

    def __init__(self, message: str, *, raised: bool = False) -> None:
        self.message = message
        self.raised = raised
        self.where: str | None = None
        super().__init__(message)

    def within(self, where: str) -> PluginError:
        """This error, saying where it happened (``make-sandwich, trial 0``), if it does not yet."""
        if self.where is None:
            self.where = where
            self.message = f"{self.message} ({where})"
            self.args = (self.message,)
        return self


class ReplayDivergence(AltlError):
    """Replaying a session produced a query or update different from the recorded one."""

    exit_code = 1


class OutputError(AltlError):
    """A file altl was writing could not be written: the system refused (a full disk, a folder that is
    gone, no permission). Exit 1: the input is fine, the place to write is not."""


class SessionFileExists(SessionFileError):
    """A session file altl was to create exists already (altl never overwrites one); ``path`` names it."""

    def __init__(self, path: str) -> None:
        self.path = path
        super().__init__(f"{path}: already exists; altl never overwrites a session file")

    def __reduce__(self) -> tuple[type, tuple[str]]:  # from a worker process: rebuilt from its path
        return type(self), (self.path,)
