"""The stderr progress printer: stage, count, rate and ETA, only for stages slower than about
a second, off when stderr is not a terminal unless forced."""

import io

from freeform.cli.progress import Printer
from freeform.engine.progress import format_line


class Clock:
    def __init__(self):
        self.t = 0.0

    def __call__(self):
        return self.t


def test_printer_shows_only_stages_slower_than_a_second():
    out, clock = io.StringIO(), Clock()
    p = Printer(out, enabled=True, clock=clock)
    p("layout", 0, 2, "passes")
    clock.t = 0.5
    p("layout", 2, 2, "passes")  # done within a second: nothing
    p("strands", 0, 3, "passes")
    clock.t = 2.5
    p("strands", 1, 3, "passes")  # 2 s in: shown, with rate and ETA
    p.close()
    text = out.getvalue()
    assert "layout" not in text
    assert "strands: 1/3 passes, 0.5/s, ETA 4 s (2 s)" in text and text.endswith("\n")


def test_printer_is_off_when_stderr_is_not_a_terminal_unless_forced():
    assert Printer(io.StringIO()).enabled is False  # StringIO is not a tty
    assert Printer(io.StringIO(), enabled=True).enabled is True
    assert Printer.for_flags(quiet=True, progress=True) is None


def test_format_line_without_total_has_no_eta():
    line = format_line("radii", 3, None, "Newton steps", 6.0)
    assert line == "radii: 3 Newton steps, 0.5/s (6 s)"
    assert format_line("radii", 0, None, "", 2.0) == "radii: 0 (2 s)"


def test_the_ticker_rewrites_a_line_no_report_has_come_for():
    import time

    out, clock = io.StringIO(), Clock()
    p = Printer(out, enabled=True, clock=clock, tick=0.02)
    p("draw", 1, 4, "tiles")  # one GPU tile: seconds without a report
    clock.t = 3.0
    deadline = time.monotonic() + 5.0
    while "(3 s)" not in out.getvalue() and time.monotonic() < deadline:
        time.sleep(0.01)
    p.close()
    assert "draw: 1/4 tiles, 0.333/s, ETA 9 s (3 s)" in out.getvalue()
    text = out.getvalue()
    clock.t = 10.0
    time.sleep(0.1)  # closed: the ticker has stopped
    assert out.getvalue() == text and text.endswith("\n")


def test_without_a_ticker_a_quiet_stage_prints_nothing():
    import time

    out, clock = io.StringIO(), Clock()
    p = Printer(out, enabled=True, clock=clock)
    p("draw", 1, 4, "tiles")
    clock.t = 3.0
    time.sleep(0.1)
    assert out.getvalue() == ""
    p.close()
