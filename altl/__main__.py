"""``python -m altl``: the same as the ``altl`` command."""

from altl.cli.entry import main

main()
