"""The library's messages.  Every module logs under "lmpdem" (``logging.getLogger(__name__)``),
so a caller silences, captures or shows them with the logging module (``logging.basicConfig(
level=logging.INFO)`` shows how a packing goes); the command line shows them as one
``lmpdem: ...`` line each on stderr (``show``)."""
from __future__ import annotations

import logging
import sys

LOGGER = logging.getLogger("lmpdem")
LOGGER.addHandler(logging.NullHandler())   # a library prints nothing unless its caller asks


class _Lines(logging.Handler):
    """``lmpdem[ TAG]: [warning: ]message`` on stderr (a record's ``tag``: the command that
    says it, as in ``lmpdem run: ...``), from rank 0 only."""

    def __init__(self, rank: int):
        super().__init__()
        self.rank = rank

    def emit(self, record: logging.LogRecord) -> None:
        if self.rank != 0:
            return
        tag = getattr(record, "tag", "")
        level = f"{record.levelname.lower()}: " if record.levelno >= logging.WARNING else ""
        sys.stderr.write(f"lmpdem{' ' + tag if tag else ''}: {level}{record.getMessage()}\n")
        sys.stderr.flush()


def show(level: int, rank: int = 0) -> logging.Handler:
    """Print the library's messages from ``level`` up on stderr (the command line: INFO, -q
    WARNING, -v DEBUG) until ``hide`` is given the handler returned."""
    LOGGER.setLevel(level)
    handler = _Lines(rank)
    LOGGER.addHandler(handler)
    return handler


def hide(handler: logging.Handler) -> None:
    """Undo ``show``: a command run inside a Python process (a test, a notebook) leaves the
    logger as it found it."""
    LOGGER.removeHandler(handler)
    LOGGER.setLevel(logging.NOTSET)
