"""Issue 26's cross-check: NREL FASTSim 3.1.0's bundled conventional cars driven by FASTSim itself
(its Python API) and by this project on the imported files, on FASTSim's own UDDS and HWFET.

Fuel energy must agree within 1 %. What still differs, and how each difference is handled here:

- Braking: FASTSim's engine fuels the auxiliaries at every step and its friction brakes take
  every braking joule; our conventional car brakes through its closed clutch, so in light
  braking its wheels drive part of the crank's auxiliaries. ``--set
  braking_drives_auxiliaries=off`` drives ours as FASTSim does, and the check runs with it; the
  default lies below FASTSim (the auxiliaries' fuel saved), which the test asserts too.
- The launch: our imported car has a launch clutch whose slip loss FASTSim does not have
  (``--set clutch_slip=off``).
- The engine map: our ``power_efficiency_engine`` tabulates FASTSim's curve over power on a
  geometric speed x torque grid (bilinear between nodes, within about 0.2 % of the curve).
- What the import cannot represent is refused, not approximated: thermal, cabin and HVAC models
  (the ``*_thrml`` files), and an efficiency of 0 at zero power (FASTSim's 2026 Chrysler
  Pacifica: our curve needs a positive efficiency at every node). ``REFUSED`` names each
  bundled conventional car that does not import and the field its error must name.

Without the ``fastsim`` package the tests print ``SKIP:`` and pass; with
``HYBRID_EMS_REQUIRE_SHARED=1`` (as ``.ci/run`` sets, and installs ``fastsim==3.1.0``) they fail.
"""

from __future__ import annotations

import csv
import json
import os
from pathlib import Path
from typing import Dict, List, Tuple

import pytest

from conftest import xtask

# Bundled conventional cars that FASTSim 3.1.0 carries and the import refuses, with the field
# the refusal must name: a new refusal, or one of these importing, fails the test.
REFUSED = {
    "2026_Chrysler_Pacifica_Select.yaml": "engine.efficiencies[0]",
    "2026_Chrysler_Pacifica_Select_thrml.yaml": "`cabin`",
}
CYCLES = ("udds", "hwfet")
# FASTSim-like driving: no clutch slip loss at launch, braking fuels the auxiliaries.
AS_FASTSIM = ["--set", "clutch_slip=off", "--set", "braking_drives_auxiliaries=off"]


def fastsim_or_skip():
    """The ``fastsim`` module, or a skip saying why (a failure under HYBRID_EMS_REQUIRE_SHARED)."""
    try:
        import fastsim  # noqa: PLC0415 (optional dependency)
    except ImportError:
        why = "SKIP: test_fastsim: needs the fastsim package (pip install fastsim==3.1.0)"
        if os.environ.get("HYBRID_EMS_REQUIRE_SHARED") == "1":
            pytest.fail(why + ", and HYBRID_EMS_REQUIRE_SHARED=1 is set")
        print(why)
        pytest.skip(why)
    assert fastsim.__version__ == "3.1.0", fastsim.__version__
    return fastsim


def conventional_cars(fsim) -> List[str]:
    """FASTSim's bundled vehicles whose powertrain is conventional."""
    out = []
    for name in fsim.Vehicle.list_resources():
        v = fsim.Vehicle.from_resource(str(name))
        if "Conv" in v.to_dict()["pt_type"]:
            out.append(str(name))
    return sorted(out)


def fastsim_fuel_j(fsim, vehicle: str, cycle: str) -> float:
    """FASTSim's fuel energy (J) for its vehicle on its cycle."""
    sd = fsim.SimDrive(
        fsim.Vehicle.from_resource(vehicle), fsim.Cycle.from_resource(f"{cycle}.csv")
    )
    sd.run()
    return sd.to_dict()["veh"]["pt_type"]["Conv"]["fc"]["state"]["energy_fuel_joules"]


def write_cycle(fsim, cycle: str, out: Path) -> Path:
    """FASTSim's own trace as a CSV this project reads (time, speed, grade)."""
    c = fsim.Cycle.from_resource(f"{cycle}.csv").to_dict()
    with out.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time_s", "speed_m_s", "grade"])
        w.writerows(zip(c["time_seconds"], c["speed_meters_per_second"], c["grade"]))
    return out


def ours_fuel_j(vehicle: Path, lhv_j_g: float, cycle: Path, extra: List[str]) -> float:
    code, out, err = xtask(
        ["simulate", "--vehicle", str(vehicle), "--cycle", str(cycle), "--json"] + extra
    )
    assert code == 0, err
    return json.loads(out)["fuel_g"] * lhv_j_g


def imported(fsim, name: str, tmp: Path) -> Tuple[Path, Dict]:
    """FASTSim's vehicle as FASTSim writes it, and our import of it (or its refusal)."""
    yaml = tmp / name
    yaml.write_text(fsim.Vehicle.from_resource(name).to_yaml())
    code, out, err = xtask(["import", "fastsim", str(yaml)])
    return yaml, (json.loads(out) if code == 0 else {"error": err})


def test_fastsims_conventional_cars_burn_what_fastsim_burns(tmp_path):
    fsim = fastsim_or_skip()
    cars = conventional_cars(fsim)
    assert "2012_Ford_Fusion.yaml" in cars, cars
    cycles = {c: write_cycle(fsim, c, tmp_path / f"{c}.csv") for c in CYCLES}
    checked = []
    for name in cars:
        yaml, ours = imported(fsim, name, tmp_path)
        if name in REFUSED:
            assert "error" in ours, f"{name} imports now: check it and take it off REFUSED"
            assert REFUSED[name] in ours["error"], ours["error"]
            continue
        assert "error" not in ours, f"{name}: {ours.get('error')}"
        lhv = ours["engine"]["lhv_j_g"]
        for cycle, trace in cycles.items():
            theirs = fastsim_fuel_j(fsim, name, cycle)
            as_fastsim = ours_fuel_j(yaml, lhv, trace, AS_FASTSIM)
            default = ours_fuel_j(yaml, lhv, trace, ["--set", "clutch_slip=off"])
            ratio = as_fastsim / theirs
            print(
                f"{name} {cycle}: FASTSim {theirs / 1e6:.4f} MJ, ours {as_fastsim / 1e6:.4f} MJ"
                f" (ratio {ratio:.6f}); braking through the clutch {default / 1e6:.4f} MJ"
                f" (ratio {default / theirs:.6f})"
            )
            assert abs(ratio - 1.0) < 0.01, f"{name} on {cycle}: ratio {ratio}"
            # The one model difference the switch removes: wheels driving the auxiliaries save
            # fuel where FASTSim burns it.
            assert default < as_fastsim, f"{name} on {cycle}: {default} >= {as_fastsim}"
            checked.append((name, cycle))
    assert ("2012_Ford_Fusion.yaml", "udds") in checked and len(checked) >= 2, checked
