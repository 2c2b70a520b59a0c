"""The GIL is released while Rust computes, and Ctrl-C (SIGINT) interrupts a long solve."""

from __future__ import annotations

import signal
import subprocess
import sys
import threading
import time

import hybrid_ems as he


def test_python_threads_run_while_the_dp_solves():
    ticks = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.005)

    t = threading.Thread(target=tick)
    t.start()
    try:
        started = time.perf_counter()
        he.optimize(he.Vehicle.preset("civic_ima_mt"), he.Cycle.builtin("nedc"))
        ended = time.perf_counter()
    finally:
        done.set()
        t.join()
    during = [x for x in ticks if started < x < ended]
    # With the GIL held the thread could not run at all during the solve (about 0.5 s).
    assert len(during) >= 10, (len(during), ended - started)


CHILD = r"""
import sys, time, hybrid_ems as he
car, nedc = he.Vehicle.preset("civic_ima_mt"), he.Cycle.builtin("nedc")
print("ready", flush=True)
t = time.perf_counter()
try:
    he.optimize(car, nedc, grid_j=5)
except KeyboardInterrupt:
    print(f"interrupted after {time.perf_counter() - t:.2f}", flush=True)
    # The package still works after an interrupted solve.
    r = he.optimize(car, he.Cycle.builtin("ece"), grid_j=1000)
    print("again", r.fuel_g > 0, flush=True)
    sys.exit(0)
print("finished", flush=True)
sys.exit(3)
"""


def test_ctrl_c_interrupts_a_long_solve():
    p = subprocess.Popen([sys.executable, "-c", CHILD], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "ready"
    # The 5 J grid's cost matrix takes a few seconds, its solve far longer (about a minute
    # on 2 cores): a signal while solving must end it within a moment.
    time.sleep(6.0)
    sent = time.perf_counter()
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=60)
    waited = time.perf_counter() - sent
    assert p.returncode == 0, (out, err)
    assert "interrupted after" in out and "again True" in out, (out, err)
    assert "panicked" not in err, err
    assert waited < 20, waited
