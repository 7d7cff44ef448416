"""Ctrl-C during any long call (build, batch, ascent, envelope, verify): KeyboardInterrupt within a
tenth of the call's own time here (measured on a shorter call, not a wall-clock bound), nothing
written.
The interrupt is what Ctrl-C delivers, a SIGINT to the main thread, sent from a timer thread."""

from __future__ import annotations

import os
import signal
import threading
import time

import pytest

import aerostat


@pytest.fixture(autouse=True)
def sigint_raises():
    """Ctrl-C's Python behaviour even where the test runs with SIGINT ignored (a shell's
    background job): Python then installs no handler of its own, and nothing would raise."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def interrupt_after(seconds: float) -> list:
    sent: list = []

    def fire() -> None:
        sent.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)

    threading.Timer(seconds, fire).start()
    return sent


def timed(call) -> float:
    """Seconds `call()` takes here."""
    started = time.perf_counter()
    call()
    return time.perf_counter() - started


def test_interrupting_a_batch(small_db):
    db = aerostat.open(small_db)

    def targets(n: int) -> dict:
        return {"drift_m": [100.0 + (k % 977) * 7.0 for k in range(n)], "altitude_m": [8000.0 - (k % 613) for k in range(n)]}

    # the rate here, from a small batch; the interrupted batch would take 20 times the delay
    small = 2_000
    per_row = timed(lambda: db.batch(targets(small))) / small
    delay = 0.5
    n = max(small, int(20 * delay / per_row))
    whole = n * per_row
    batch = targets(n)
    started = time.perf_counter()
    sent = interrupt_after(delay)
    with pytest.raises(KeyboardInterrupt):
        db.batch(batch)
    stopped = time.perf_counter()
    assert sent, f"the batch of {n} rows (~{whole:.1f} s here) finished within {delay} s"
    assert stopped - sent[0] < 0.1 * whole, f"stopped {stopped - sent[0]:.2f} s after the interrupt, of ~{whole:.1f} s"
    assert stopped - started >= delay
    # the database still answers afterwards
    assert db.query(drift_m=478, altitude_m=864).summary["status"] == "exact"


def test_interrupting_a_build_leaves_no_file(tmp_path):
    # what 7,400 diameters take here (a minute or so), from 74 of them
    whole = 100 * timed(lambda: aerostat.build(tmp_path / "small.parquet", d_step_m=0.1))
    (tmp_path / "small.parquet").unlink()
    path = tmp_path / "big.parquet"
    delay = min(0.5, whole / 20)
    sent = interrupt_after(delay)
    with pytest.raises(KeyboardInterrupt):
        aerostat.build(path, d_step_m=0.001)
    stopped = time.perf_counter()
    assert sent, f"the build (~{whole:.1f} s here) finished within {delay:.2f} s"
    assert stopped - sent[0] < 0.1 * whole, f"stopped {stopped - sent[0]:.2f} s after the interrupt, of ~{whole:.1f} s"
    assert list(tmp_path.iterdir()) == []


def test_a_progress_callback_sees_the_build_and_can_stop_it(tmp_path):
    seen = []
    aerostat.build(tmp_path / "a.parquet", d_step_m=0.2, length_samples=11, progress=lambda done, total: seen.append((done, total)))
    assert seen[-1] == (37, 37) and all(t == 37 for _, t in seen)

    def stop(done: int, total: int) -> None:
        if done > 0:
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        aerostat.build(tmp_path / "b.parquet", d_step_m=0.005, progress=stop)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.parquet"]


@pytest.mark.parametrize(
    "call, scale",
    [
        # minutes of segment marching (0.1 mm segments); 100 times shorter at 1 cm
        (lambda k: aerostat.ascent(method="segments", segment_length_m=0.0001 * k), 100),
        # 10,000 speeds at the tightest ODE tolerance (~20 s); 100 speeds
        (lambda k: aerostat.envelope(5, 1000, wind_m_per_s=(1, 8), samples=10_000 // k, ode_relative_tolerance=1e-14), 100),
        (lambda k: aerostat.profile(1500, method="segments", segment_length_m=0.0001 * k), 100),
    ],
    ids=["ascent", "envelope", "profile"],
)
def test_interrupting_a_long_model_call(call, scale):
    # what the whole call takes here, from one `scale` times shorter; the interrupt comes at a
    # twentieth of it (at most half a second) and the stop within a tenth of it
    whole = scale * timed(lambda: call(scale))
    delay = min(0.5, whole / 20)
    sent = interrupt_after(delay)
    with pytest.raises(KeyboardInterrupt):
        call(1)
    stopped = time.perf_counter()
    assert sent, f"the call (~{whole:.1f} s here) finished within {delay:.2f} s"
    assert stopped - sent[0] < 0.1 * whole, f"stopped {stopped - sent[0]:.2f} s after the interrupt, of ~{whole:.1f} s"
