"""Progress displays (webline.progress): the compile message at once, a bar only for work
that lasts, nothing when quiet, and never anything on stdout (where --json output goes)."""

from __future__ import annotations

import io

from rich.console import Console

from webline import progress


def recording_console() -> tuple[Console, io.StringIO]:
    text = io.StringIO()
    return Console(file=text, force_terminal=True, width=120), text


def test_compiling_is_said_at_once_and_the_bar_follows_the_run():
    """The first run of a topology says that it compiles the engine (before any delay:
    a compile is never short), then shows the simulated time, and how long the compile took."""
    console, text = recording_console()
    with progress.RunDisplay("startup", 10.0, delay=3600.0, console=console, quiet=False) as display:
        display.on_stage("compiling")
        assert display.bar.shown
        display.on_stage("running")
        display.progress(5.0, 10.0)
        display.bar.progress.refresh()
        display.compiled(12.5)
    output = text.getvalue()
    assert "compiling the engine for this line topology" in output
    assert "5 of 10 s" in output
    assert "compiled the engine in 12.5 s" in output


def test_short_work_shows_no_bar():
    """Work that ends before the delay shows nothing: no flicker for a quick run."""
    console, text = recording_console()
    with progress.RunDisplay("quick", 1.0, delay=3600.0, console=console, quiet=False) as display:
        display.on_stage("running")
        display.progress(1.0, 1.0)
        display.compiled(0.0)  # nothing compiled: nothing said
    assert not display.bar.shown and text.getvalue() == ""


def test_quiet_shows_nothing():
    """--quiet (set_quiet) turns every display off, the compile message too."""
    console, text = recording_console()
    progress.set_quiet(True)
    try:
        with progress.RunDisplay("startup", 10.0, delay=0.0, console=console) as display:
            display.on_stage("compiling")
            display.progress(5.0, 10.0)
            display.compiled(3.0)
        with progress.CountDisplay("scenarios", 4, delay=0.0, console=console) as count:
            count.advance()
    finally:
        progress.set_quiet(False)
    assert text.getvalue() == ""


def test_displays_never_write_to_stdout(capsys):
    """The default console is stderr: a command's --json output on stdout stays JSON."""
    with progress.RunDisplay("startup", 10.0, delay=0.0, quiet=False) as display:
        display.on_stage("compiling")
        display.progress(5.0, 10.0)
        display.compiled(3.0)
    with progress.CountDisplay("scenarios", 3, delay=0.0, quiet=False) as count:
        for _ in range(3):
            count.advance()
    captured = capsys.readouterr()
    assert captured.out == ""
    assert "compiled the engine in 3 s" in captured.err


def test_count_display_counts():
    """Scenarios done are counted, and shown against the total."""
    console, text = recording_console()
    with progress.CountDisplay("scenarios", 8, delay=0.0, console=console, quiet=False) as count:
        count.advance(3)
        count.callback()(5)
        count.bar.progress.refresh()
        assert count.done == 5
    assert "5 of 8 scenarios" in text.getvalue()


def test_counting_runs_counts_every_run_inside():
    """An experiment's runs are counted without it passing callbacks: each simulate call
    made inside ``counting_runs`` advances the display once, a failed one too."""
    from conftest import ideal_control, idler_section
    from webline import RK4, Scenario, SpeedProfile, simulate

    sc = Scenario(profile=SpeedProfile([(0.0, 1.0)]), control=ideal_control(), duration=0.01, dt=1e-4,
                  initial_tension=50.0)
    console, _ = recording_console()
    with progress.counting_runs("runs", console=console, quiet=False) as count:
        simulate(idler_section(), sc)
        simulate(idler_section(), sc, RK4(dt=1e-4))
    assert count.done == 2
    simulate(idler_section(), sc)  # outside: not counted
    assert count.done == 2


def test_throttled_reports_pass_at_most_once_per_interval():
    """The first report passes at once; later ones only when the interval has passed since
    the last one passed (a fake clock: wall time is not what is tested)."""
    passed, now = [], [0.0]
    report = progress.throttled(lambda done, total: passed.append(done), interval=0.1, clock=lambda: now[0])
    for clock, done in ((0.0, 0.0), (0.05, 1.0), (0.11, 2.0), (0.15, 3.0), (0.2, 4.0), (0.26, 5.0)):
        now[0] = clock
        report(done, 10.0)
    assert passed == [0.0, 2.0, 5.0]


def test_the_adaptive_run_reports_its_progress_along_the_run(monkeypatch):
    """Like the fixed-step engine's polled display, the adaptive driver reports the
    simulated time as it goes, not only at its start and end: with no throttle, once per
    accepted step, rising from 0 to the end of the run."""
    from conftest import idler_section, ideal_control
    from webline import Scenario, SpeedProfile, simulate
    from webline.solvers import Adaptive

    monkeypatch.setattr(progress, "REPORT_INTERVAL", 0.0)
    scenario = Scenario(profile=SpeedProfile([(0.0, 0.0), (0.5, 1.0)]), duration=1.0, control=ideal_control(),
                        exit_tension=50.0, initial_tension=50.0, output_interval=0.05)
    reports = []
    result = simulate(idler_section(), scenario, Adaptive(rtol=1e-6, atol=1e-8),
                      progress=lambda done, total: reports.append((done, total)))
    times = [done for done, _ in reports]
    assert {total for _, total in reports} == {1.0}
    assert times[0] == 0.0 and times[-1] == float(result.time[-1]) == 1.0
    inside = [t for t in times if 0.0 < t < 1.0]
    assert len(inside) >= result.statistics.steps - 2  # every accepted step but the first (t_old = 0)
    assert len(inside) > 10 and all(a <= b for a, b in zip(times, times[1:]))
