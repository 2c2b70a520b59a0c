"""Quickstart: the DP optimum of the Honda Civic IMA on NEDC, its SOC and engine points.

    pip install ./crates/python matplotlib
    python crates/python/examples/quickstart.py [OUT.png]

Without matplotlib it prints the numbers only.
"""

import sys

import numpy as np

import hybrid_ems as he

car = he.Vehicle.preset("civic_ima_mt")
nedc = he.Cycle.builtin("nedc")
r = he.optimize(car, nedc, model="V", grid_j=100)

print(f"{r.vehicle} on {r.cycle}: {r.fuel_g:.1f} g, {r.fuel_l_per_100km:.3f} l/100 km")
print(f"SOC {r.soc_start:.3f} -> {r.soc_end:.3f}; modes {r.detail['mode_seconds']}")

t = r.trajectory
on = t["engine_w"] > 0
try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed: no figure")
    sys.exit(0)

fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
a.plot(t["time_s"] + 1, t["soc"], lw=1)
a.set(xlabel="time (s)", ylabel="SOC at the step's end", title="State of charge on the optimum")
b.scatter(t["engine_speed_rad_s"][on] * 30 / np.pi, t["engine_torque_nm"][on], s=6)
b.set(xlabel="engine speed (rpm)", ylabel="engine torque (N·m)", title="Engine operating points")
fig.tight_layout()
out = sys.argv[1] if len(sys.argv) > 1 else "quickstart.png"
fig.savefig(out, dpi=120)
print(f"wrote {out}")
