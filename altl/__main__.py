"""``python -m altl``: the same as the ``altl`` command."""

from altl.cli.app import main

main()
