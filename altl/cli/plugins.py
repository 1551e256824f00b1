"""The plug-ins a command would use but cannot: one warning line each, before the command runs.

A plug-in named like a built-in strategy or teacher (or like another plug-in) is never used; the
built-in one wins. That must not go unnoticed: a researcher who installed a strategy called ``paper``
would otherwise read the built-in one's results as theirs.
"""

from __future__ import annotations

from altl.cli.output import err, say

# The commands that look strategies or teachers up by name, and which of the two each looks up.
USES = {"evaluate": ("strategies", "teachers"), "teach": ("strategies",), "replay": ("strategies",),
        "export": ("strategies",)}


def warn_shadowed_plugins(command: str | None) -> None:
    """Warn on stderr, one line each, of every installed plug-in ``command`` would not use."""
    uses = USES.get(command or "", ())
    if not uses:
        return
    lines = []
    if "strategies" in uses:
        from altl.learning.strategies import shadowed_strategies

        lines += shadowed_strategies()
    if "teachers" in uses:
        from altl.teachers.registry import shadowed_teachers

        lines += shadowed_teachers()
    messages = err()
    for line in lines:
        say(messages, "yellow", f"altl: warning: {line}")
