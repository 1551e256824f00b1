"""altl's version, in one place (the package metadata and every session file carry it)."""

__version__ = "0.1.0"
