"""Long runs: a progress callback sees the fraction done; raising from it, or
Ctrl-C, stops the run promptly; the GIL is released while the run computes."""

import os
import pathlib
import signal
import subprocess
import sys
import threading
import time

import pytest

import bearing_dynamics as b

# 0..6000 rpm every 100: about 20 s of two cores at full fidelity, so a stop that
# did not stop the run would take that long.
LONG = dict(parameter="speed_rpm", start=0, stop=6000, step=100)


def test_progress_rises_to_one():
    seen = []
    b.simulate(b.Params.paper().with_(speed_rpm=1200), duration_s=0.5, progress=seen.append)
    assert seen and seen[-1] == 1.0
    assert seen == sorted(seen) and all(0.0 <= f <= 1.0 for f in seen)
    sweep_seen = []
    b.sweep(b.Params.paper(), "speed", 1000, 1600, 200, transient_s=0.05, samples=20,
            block_size=1, progress=sweep_seen.append)
    assert sweep_seen[-1] == 1.0


class Enough(Exception):
    pass


def stop_at_once(fraction):
    raise Enough(fraction)


def test_an_exception_in_the_callback_stops_a_sweep_and_propagates():
    started = time.monotonic()
    with pytest.raises(Enough):
        b.sweep(b.Params.paper(), **LONG, progress=stop_at_once)
    # The blocks in flight end their current value (well under a second each).
    assert time.monotonic() - started < 5.0


def test_an_exception_in_the_callback_stops_a_map_and_a_simulation():
    started = time.monotonic()
    with pytest.raises(Enough):
        b.map(b.Params.paper(), "speed", "gap", x_from=0, x_to=6000, x_step=100,
              y_from=5, y_to=20, y_step=5, progress=stop_at_once)
    with pytest.raises(Enough):
        b.simulate(b.Params.paper().with_(speed_rpm=1200), duration_s=20.0, progress=stop_at_once)
    assert time.monotonic() - started < 5.0


# Python's own SIGINT handler, installed even where the test runs with SIGINT
# ignored (a background job of a non-interactive shell inherits it so, and Python
# then raises no KeyboardInterrupt at all): the test is of our Ctrl-C handling.
SCRIPT = """
import bearing_dynamics as b, signal, sys
signal.signal(signal.SIGINT, signal.default_int_handler)
print("started", flush=True)
try:
    b.sweep(b.Params.paper(), "speed_rpm", 0, 6000, 5)
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(3)
print("finished", flush=True)
"""


def test_ctrl_c_interrupts_a_sweep():
    p = subprocess.Popen([sys.executable, "-c", SCRIPT], stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "started"
    time.sleep(1.0)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=30)
    assert (p.returncode, out.strip()) == (3, "interrupted")
    assert time.monotonic() - sent < 5.0


def test_the_gil_is_released_while_a_sweep_runs():
    done = threading.Event()

    def work():
        b.sweep(b.Params.paper(), "speed", 1000, 2000, 250, transient_s=0.1, samples=200)
        done.set()

    t = threading.Thread(target=work)
    started = time.monotonic()
    t.start()
    ticks = 0
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    t.join()
    elapsed_ms = 1000.0 * (time.monotonic() - started)
    # Holding the GIL the run would leave this thread a tick or two until it ended,
    # however long it took; released, the thread ticks about once a millisecond (a
    # tenth of that on a loaded machine still passes).
    assert ticks >= 20 and ticks >= 0.1 * elapsed_ms, (ticks, elapsed_ms)
