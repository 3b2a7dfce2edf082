"""The progress bar (tqdm): fits the terminal, shows elapsed and remaining time, goes on from a
resumed run's step, ends with a line saying how the run ended; nothing in a log."""
import io
import re
from types import SimpleNamespace

from helpers import small_spec
from lmpdem import Numerics, RunOutput, UniaxialLoading, UniaxialTest, build_specimen
from lmpdem.run.reporters import ProgressBar


class Terminal(io.StringIO):
    """A terminal that reports no size (as some pseudo-terminals do): 80 columns."""

    def isatty(self):
        return True


def row(step, strain=-1e-3, stress=-5e6):
    return {"step": step, "strain": strain, "stress": stress, "n_broken_tension": 3, "n_broken_shear": 1}


def lines(text):
    return [ln for ln in re.split(r"[\r\n]", text) if ln.strip()]


def test_a_resumed_run_goes_on_from_its_step_and_the_last_line_says_how_it_ended():
    term = Terminal()
    bar = ProgressBar(every=10, total_steps=10_000, stream=term)
    run = SimpleNamespace(rank=0, end=None)
    for step in (6000, 7000, 8000):        # resumed from a checkpoint at step 6000
        bar.report(run, row(step))
    run.end = {"status": "stopped", "stop_reason": "stress below 0.3 x peak"}
    bar.finish(run)
    shown = lines(term.getvalue())
    assert shown[0].lstrip().startswith("60%"), shown     # not 0 %: the resumed run's offset
    assert all(len(ln) <= 80 for ln in shown), [len(ln) for ln in shown]
    assert re.search(r"\d\d:\d\d<", shown[-2]) and "strain -0.1000 %, -5.000 MPa, 4 broken" in shown[-2], shown
    assert shown[-1].startswith("stopped (stress below 0.3 x peak) at step 8000 (80 % of 10000) after "), shown


def test_nothing_is_written_into_a_log():
    log = io.StringIO()
    bar = ProgressBar(every=10, total_steps=100, stream=log)
    run = SimpleNamespace(rank=0, end=None)
    bar.report(run, row(50))
    run.end = {"status": "finished", "stop_reason": "final strain"}
    bar.finish(run)
    assert log.getvalue() == ""


def test_a_run_stopped_by_its_stop_rule_ends_with_that_line(tmp_path):
    term = Terminal()
    sp = build_specimen(small_spec("compression"))
    loading = UniaxialLoading("compression", strain_rate=1.0, final_strain=0.012, stop_fraction=0.5)
    test = UniaxialTest(sp, loading, Numerics(damping=0.08), RunOutput(progress=False, every=200))
    test.add_reporter(ProgressBar(200, test.total_steps, stream=term))
    summary = test.run(tmp_path / "p.h5")
    last = lines(term.getvalue())[-1]
    assert summary["status"] == "stopped", summary["status_line"]
    assert last.startswith(f"stopped (stress below 0.5 x peak) at step {summary['steps']} ("), last
