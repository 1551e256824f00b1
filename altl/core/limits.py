"""The bounds of what a session file holds, shared by the command line that takes the values and the
reader that checks them, so that every session altl records also replays."""

MAX_SEED = 2**63 - 1  # seeds and trial numbers: JSON integers that every reader takes as int64
# Demonstrations before active learning starts, each a stack on the table. A record asking for more is
# none altl wrote, and its replay would only wait on answers the record cannot give.
MAX_DEMOS = 10_000
