"""Ctrl-C during any long call (build, batch, ascent, envelope, verify): KeyboardInterrupt within a
second, nothing written.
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


def test_interrupting_a_batch(small_db):
    db = aerostat.open(small_db)
    # ~50k nearest-design rows: many seconds of work
    n = 50_000
    targets = {"drift_m": [100.0 + (k % 977) * 7.0 for k in range(n)], "altitude_m": [8000.0 - (k % 613) for k in range(n)]}
    started = time.perf_counter()
    sent = interrupt_after(0.5)
    with pytest.raises(KeyboardInterrupt):
        db.batch(targets)
    stopped = time.perf_counter()
    assert sent, "the batch finished before the interrupt: make it longer"
    assert stopped - sent[0] < 1.0, f"stopped {stopped - sent[0]:.2f} s after the interrupt"
    assert stopped - started > 0.4
    # the database still answers afterwards
    assert db.query(drift_m=478, altitude_m=864).summary["status"] == "exact"


def test_interrupting_a_build_leaves_no_file(tmp_path):
    path = tmp_path / "big.parquet"
    sent = interrupt_after(0.5)
    with pytest.raises(KeyboardInterrupt):
        aerostat.build(path, d_step_m=0.001)  # 7,400 diameters: a minute of work
    stopped = time.perf_counter()
    assert sent and stopped - sent[0] < 1.0, f"stopped {stopped - sent[0]:.2f} s after the interrupt"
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
    "call",
    [
        # minutes of segment marching (0.1 mm segments)
        lambda: aerostat.ascent(method="segments", segment_length_m=0.0001),
        # 10,000 speeds at the tightest ODE tolerance: ~20 s
        lambda: aerostat.envelope(5, 1000, wind_m_per_s=(1, 8), samples=10_000, ode_relative_tolerance=1e-14),
        lambda: aerostat.profile(1500, method="segments", segment_length_m=0.0001),
    ],
    ids=["ascent", "envelope", "profile"],
)
def test_interrupting_a_long_model_call(call):
    sent = interrupt_after(0.5)
    with pytest.raises(KeyboardInterrupt):
        call()
    stopped = time.perf_counter()
    assert sent, "the call finished before the interrupt: make it longer"
    assert stopped - sent[0] < 1.0, f"stopped {stopped - sent[0]:.2f} s after the interrupt"
