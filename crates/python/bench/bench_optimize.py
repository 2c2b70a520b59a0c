"""What calling `hybrid_ems.optimize` costs against the same solve in the CLI.

    python crates/python/bench/bench_optimize.py [--runs 9] [--grid-j 100] [--xtask PATH]

Times, on the thesis's problem (Civic IMA, NEDC, model V), the median wall time of
(a) `hybrid_ems.optimize(...)` in this process (vehicle assembly, cost matrix, solve,
    reconstruction, result JSON and per-step CSV, conversion to a Python object),
(b) `xtask optimize --json` as a process (the CLI: the same work plus start-up and printing),
(c) the Rust work alone, as the result reports it (cost_seconds + solve_seconds),
and prints the overhead of (a) against (b) and against (c). The issue's target: (a) <= 1.05 (b).
Runs alternate between (a) and (b), so both see the same load on the machine.
"""

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import hybrid_ems as he

REPO = Path(__file__).resolve().parents[3]


def main() -> int:
    p = argparse.ArgumentParser()
    p.add_argument("--runs", type=int, default=9)
    p.add_argument("--grid-j", type=float, default=100.0)
    p.add_argument("--xtask", default=os.environ.get("HYBRID_EMS_XTASK"))
    a = p.parse_args()
    if a.xtask:
        xtask = [a.xtask]
    else:
        # The binary itself, not `cargo xtask`, whose own start would be counted against the CLI.
        subprocess.run(["cargo", "build", "--release", "-q", "-p", "xtask"], cwd=REPO, check=True)
        target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
        xtask = [str(target / "release" / "xtask")]
    args = ["optimize", "--grid-j", str(a.grid_j), "--json"]
    subprocess.run(xtask + args, cwd=REPO, check=True, capture_output=True)  # warm up
    car, nedc = he.Vehicle.preset("civic_ima_mt"), he.Cycle.builtin("nedc")
    he.optimize(car, nedc, grid_j=a.grid_j)
    py, cli, rust = [], [], []
    for _ in range(a.runs):
        t = time.perf_counter()
        r = he.optimize(car, nedc, grid_j=a.grid_j)
        py.append(time.perf_counter() - t)
        rust.append(r.cost_seconds + r.solve_seconds)
        t = time.perf_counter()
        subprocess.run(xtask + args, cwd=REPO, check=True, capture_output=True)
        cli.append(time.perf_counter() - t)
    m = {k: statistics.median(v) for k, v in (("python", py), ("cli", cli), ("rust", rust))}
    print(f"grid {a.grid_j:g} J, {a.runs} runs, medians:")
    print(f"  hybrid_ems.optimize      {m['python']:.4f} s")
    print(f"  xtask optimize --json    {m['cli']:.4f} s   (a process: {xtask[0]})")
    print(f"  Rust cost + solve        {m['rust']:.4f} s   (as the result reports)")
    print(f"  Python / CLI             {m['python'] / m['cli']:.3f}  (target <= 1.05)")
    print(f"  Python / Rust solve      {m['python'] / m['rust']:.3f}")
    return 0 if m["python"] <= 1.05 * m["cli"] else 1


if __name__ == "__main__":
    sys.exit(main())
