"""The command line: Typer commands, what they draw, and the teacher at the terminal.

This is the only layer that prints, reads the terminal and exits.
"""

from altl.cli.app import app, main

__all__ = ["app", "main"]
