"""One module per ``altl`` command (validate and show together: both read a task file)."""
