"""Progress bars (tqdm, through ``tqdm.auto``: a widget in a notebook, else one line fitted to the
terminal's width), for runs and packings; none where the stream is neither a terminal nor a
notebook (a log file), which gets the "lmpdem" logger's messages instead (``logs``)."""
from __future__ import annotations

import os
import sys


def bar(total=None, initial: int = 0, stream=None, **kw):
    """A tqdm bar on ``stream`` (default stderr); ``bar(...).disable`` tells whether it shows."""
    # imported here: nothing without a bar loads tqdm (nor, in a notebook, ipywidgets)
    from tqdm.auto import tqdm
    from tqdm.notebook import tqdm as widget

    stream = stream or sys.stderr
    notebook = issubclass(tqdm, widget)
    try:
        columns = os.get_terminal_size(stream.fileno()).columns
    except (OSError, ValueError, AttributeError):
        columns = 0
    # a terminal that reports no size (some pseudo-terminals) gets 80 x 24
    fit = {} if notebook else {"dynamic_ncols": True} if columns else {"ncols": 80, "nrows": 24}
    # a notebook without ipywidgets gets tqdm's text bar, which it redraws in place too
    shown = notebook or stream.isatty() or "ipykernel" in sys.modules
    return tqdm(total=total, initial=initial, file=stream, disable=not shown, mininterval=0.5, leave=True,
                **fit, **kw)
