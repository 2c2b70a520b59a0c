"""Regenerates `fastsim_hev.json`: NREL FASTSim 3.1.0's own rule-based control on its bundled
HEVs that this project imports, on FASTSim's UDDS and HWFET (fuel energy, start and end SOC).

    python3 -m venv /tmp/fsvenv && /tmp/fsvenv/bin/pip install fastsim==3.1.0
    /tmp/fsvenv/bin/python studies/fastsim/regenerate.py > studies/fastsim/fastsim_hev.json

The study's `fastsim` experiment reads the file; FASTSim is not needed to run the study.
"""

import json

import fastsim as fsim

# FASTSim's bundled HEVs that import here (the Sonata Hybrid carries a cabin model, refused).
VEHICLES = ["2016_TOYOTA_Prius_Two.yaml"]
CYCLES = ["udds", "hwfet"]


def run(vehicle: str, cycle: str) -> dict:
    sd = fsim.SimDrive(fsim.Vehicle.from_resource(vehicle), fsim.Cycle.from_resource(f"{cycle}.csv"))
    sd.run()
    hev = sd.to_dict()["veh"]["pt_type"]["HEV"]
    soc = sd.to_dataframe()["veh.pt_type.HEV.res.history.soc"].to_numpy()
    return {
        "vehicle": vehicle,
        "cycle": cycle,
        "fuel_energy_j": hev["fc"]["state"]["energy_fuel_joules"],
        "soc_start": float(soc[0]),
        "soc_end": float(hev["res"]["state"]["soc"]),
    }


print(json.dumps({
    "source": "NREL FASTSim 3.1.0 (PyPI fastsim==3.1.0, Apache-2.0): fastsim.SimDrive(Vehicle.from_resource(vehicle), Cycle.from_resource(cycle + '.csv')).run(), its default rule-based HEV control; fuel_energy_j = veh.pt_type.HEV.fc.state.energy_fuel_joules, soc_end = res.state.soc; written by studies/fastsim/regenerate.py",
    "fastsim_version": fsim.__version__,
    "runs": [run(v, c) for v in VEHICLES for c in CYCLES],
}, indent=2))
