"""The bounds of what a session file holds, shared by the command line that takes the values and the
reader that checks them, so that every session altl records also replays; and of what the learner holds."""

MAX_SEED = 2**63 - 1  # seeds and trial numbers: JSON integers that every reader takes as int64
# Demonstrations before active learning starts, each a stack on the table. A record asking for more is
# none altl wrote, and its replay would only wait on answers the record cannot give.
MAX_DEMOS = 10_000
# Trials of one evaluate cell, and worker processes: every trial is planned before the first runs.
MAX_TRIALS = 100_000
MAX_WORKERS = 256
# Scene ids: recorded as JSON integers, which JSON readers (Foxglove's too) hold as doubles, exact only
# up to 2^53 - 1; a larger id would reach them as another number.
MAX_SCENE_ID = 2**53 - 1
MAX_ATTRIBUTES = 24  # a hypothesis is a bitmask over the attributes: 2**24 of them is 64 MiB as uint32
