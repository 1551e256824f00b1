"""The ``altl`` program (``altl``, ``python -m altl``): Ctrl-C, SIGTERM and SIGHUP are caught from its
first moment.

Before the command line is imported (typer, rich, the commands: most of the start-up time), each stop
is made the exception ``altl.core.stops`` records, so that one landing where Python drops exceptions
(importlib's own callbacks) is raised again when the command begins, and one raised during the
imports ends the program with the shell's code instead of a traceback.
"""

from __future__ import annotations

import sys


def main() -> None:
    import signal

    from altl.core.stops import STOPPING, Stopped, catch_stops_from_start

    catch_stops_from_start((signal.SIGINT, *STOPPING))
    try:
        from altl.cli.app import main as run
    except KeyboardInterrupt:
        sys.exit(130)
    except Stopped as e:
        sys.exit(e.exit_code)
    run()


if __name__ == "__main__":
    main()
