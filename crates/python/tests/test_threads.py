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
import signal, sys, time, numpy as np, hybrid_ems as he
car, nedc = he.Vehicle.preset("civic_ima_mt"), he.Cycle.builtin("nedc")
# Three NEDCs on the 10 J grid: a cost matrix, then a solve about twice as long.
v = np.tile(np.asarray(nedc.speed_m_s), 3)
long = he.Cycle.from_arrays(np.arange(len(v), dtype=float), v)
t = time.perf_counter()
he.optimize(car, long, grid_j=10)
print(f"uninterrupted {time.perf_counter() - t:.3f}", flush=True)
print("ready", flush=True)
t = time.perf_counter()
try:
    he.optimize(car, long, grid_j=10)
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
    first = p.stdout.readline().strip()
    assert first.startswith("uninterrupted "), (first, p.stderr.read() if p.poll() is not None else "")
    whole = float(first.split()[1])
    assert p.stdout.readline().strip() == "ready"
    # The same run again, signalled halfway through: past its cost matrix (about a third of
    # the run), inside the solve, which must leave within a moment (it checks every step).
    time.sleep(whole / 2)
    sent = time.perf_counter()
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=120)
    waited = time.perf_counter() - sent
    assert p.returncode == 0, (out, err)
    assert "interrupted after" in out and "again True" in out, (out, err)
    assert "panicked" not in err, err
    # The rest of the run would take half of it; leaving (and the rerun on ECE) takes far less.
    assert waited < whole / 4, (waited, whole)
