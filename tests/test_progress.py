"""Progress bars (lmpdem.progress): a packing shows its steps and how far it has settled on a
terminal, and nothing but the logger's messages in a log."""
import io
import re

from helpers import small_spec
from lmpdem import build_specimen
from lmpdem.specimen.packing import PackingSettings


class Terminal(io.StringIO):
    def isatty(self):
        return True


def test_a_packing_shows_a_bar_on_a_terminal_and_none_in_a_log(monkeypatch):
    term = Terminal()
    monkeypatch.setattr("sys.stderr", term)
    build_specimen(small_spec(packing=PackingSettings(seed=21, cache=False)))
    lines = [ln for ln in re.split(r"[\r\n]", term.getvalue()) if ln.strip()]
    assert lines and lines[-1].startswith("packing: ") and "steps" in lines[-1], lines
    assert "unbalanced force ratio" in lines[-1] and all(len(ln) <= 80 for ln in lines), lines
    log = io.StringIO()
    monkeypatch.setattr("sys.stderr", log)
    build_specimen(small_spec(packing=PackingSettings(seed=22, cache=False)))
    assert log.getvalue() == ""
