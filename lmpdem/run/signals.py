"""SIGTERM handled as Ctrl-C is: it raises ``Interrupted`` in the main thread, so a run ends
cleanly with its file marked, temporary folders go, and the CLI exits 130 (used by the CLI for
every command, by a run while it goes on, and by a study while its points run)."""
from __future__ import annotations

import signal
import threading

from ..errors import Interrupted


def _raise(signum, frame):
    raise Interrupted(signal.Signals(signum).name)


def handle_sigterm():
    """Make SIGTERM raise ``Interrupted``; returns the handler it replaced (None off the main
    thread, where signals cannot be handled)."""
    if threading.current_thread() is not threading.main_thread():
        return None
    return signal.signal(signal.SIGTERM, _raise)


def restore_sigterm(old) -> None:
    """Put back the handler ``handle_sigterm`` returned."""
    if old is not None:
        signal.signal(signal.SIGTERM, old)
