"""wheelrail._progress: a bar with ETA on a terminal, one line per long stage elsewhere, nothing for a short one."""

import io
import json

import pytest

import wheelrail._progress as P
from wheelrail._progress import Progress


class Clock:
    def __init__(self):
        self.t = 100.0

    def __call__(self):
        return self.t


@pytest.fixture
def clock(monkeypatch):
    c = Clock()
    monkeypatch.setattr(P.time, "perf_counter", c)
    return c


def test_a_short_stage_off_a_terminal_says_nothing(clock):
    out = io.StringIO()
    p = Progress("short", total=10, bar=False, stream=out)
    for i in range(1, 11):
        clock.t += 0.1
        p(i, 10)
    assert out.getvalue() == "" and p.closed


def test_a_long_stage_off_a_terminal_says_one_line_then_its_end(clock):
    out = io.StringIO()
    p = Progress("map", total=100, unit="evaluations", bar=False, stream=out)
    for i in range(1, 101):
        clock.t += 0.1  # 10 s in all: the line comes after 2 s, with an ETA from the rate so far
        p.update(i)
    p.close()
    lines = out.getvalue().splitlines()
    assert len(lines) == 2
    assert lines[0].startswith("wheelrail: map: 21/100 evaluations, ETA ") and lines[0].endswith("...")
    eta = float(lines[0].split("ETA ")[1].split(" s")[0])
    assert eta == pytest.approx(79 * 0.1, abs=0.6)  # 79 left at 10 per second
    assert lines[1] == "wheelrail: map: done, 100 evaluations in 10.0 s"


def test_on_a_terminal_a_tqdm_bar_with_rate_and_eta():
    out = io.StringIO()
    p = Progress("braking", total=4, unit="steps", bar=True, stream=out)
    for i in range(1, 5):
        p(i, 4)
    text = out.getvalue()
    assert "braking" in text and "100%" in text and "4/4" in text and "steps/s" in text


def test_json_commands_keep_stderr_quiet(capsys):
    from wheelrail.cli import main

    assert main(["braking", "--duration", "0.5", "--nx", "20", "--ny", "6", "--json"]) == 0
    out = capsys.readouterr()
    assert json.loads(out.out)["steps"] > 0 and out.err == ""
