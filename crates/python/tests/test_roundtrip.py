"""Vehicles and cycles survive to_dict / from_dict (and arrays) unchanged."""

from __future__ import annotations

import json

import numpy as np
import pytest

import hybrid_ems as he


@pytest.mark.parametrize("name", he.presets())
def test_every_preset_round_trips_through_a_dict(name):
    v = he.Vehicle.preset(name)
    d = v.to_dict()
    again = he.Vehicle.from_dict(d)
    assert again.to_dict() == d
    assert again.name == v.name and again.is_hybrid == v.is_hybrid
    assert again.source["dict"] == "dict" and len(again.source["sha256"]) == 64


def test_a_vehicle_from_its_dict_gives_the_same_optimum(tmp_path):
    v = he.Vehicle.preset("civic_ima_mt")
    nedc = he.Cycle.builtin("nedc")
    a = he.optimize(v, nedc, grid_j=1000).to_dict()
    b = he.optimize(he.Vehicle.from_dict(v.to_dict()), nedc, grid_j=1000).to_dict()
    for k in ("fuel_g", "soc_end", "detail", "grid"):
        assert a[k] == b[k]
    path = tmp_path / "v.json"
    path.write_text(json.dumps(v.to_dict()))
    assert he.Vehicle.from_file(path).to_dict() == v.to_dict()


@pytest.mark.parametrize("name", ["nedc", "ece", "udds", "ftp75", "us06", "wltc_3b"])
def test_cycles_round_trip_through_a_dict_and_arrays(name):
    c = he.Cycle.builtin(name)
    d = c.to_dict()
    again = he.Cycle.from_dict(d)
    assert again.to_dict() == d
    assert np.array_equal(again.speed_m_s, c.speed_m_s)
    assert c.time_s[0] == 0 and len(c.time_s) == len(c.speed_m_s) == c.n_steps + 1
    arr = he.Cycle.from_arrays(c.time_s, c.speed_m_s, name=name)
    assert np.array_equal(arr.speed_m_s, c.speed_m_s) and arr.name == name


def test_arrays_with_gears_and_grade_and_a_coarse_time_base():
    t = np.array([0.0, 2.0, 4.0, 6.0])
    v = np.array([0.0, 2.0, 4.0, 0.0])
    c = he.Cycle.from_arrays(t, v, gear=[0, 1, 2, 0], grade=[0.0, 0.01, 0.01, 0.0])
    assert c.n_steps == 6
    assert np.allclose(c.speed_m_s, [0, 1, 2, 3, 4, 2, 0])
    assert c.gear is not None and len(c.gear) == 6
    assert len(c.grade) == 6 and c.grade.max() > 0
    r = he.simulate(he.Vehicle.preset("jazz_1.4_mt"), c)
    assert r.distance_km > 0


def test_nedc_has_its_phases_and_gears():
    c = he.Cycle.builtin("nedc")
    assert set(c.phases) >= {"ece", "eudc"}
    assert c.gear is not None and c.gear.max() == 5
    assert c.summary()["distance_km"] == pytest.approx(11.03, abs=0.01)


def test_results_carry_numpy_columns_and_a_dict():
    r = he.simulate(he.Vehicle.preset("civic_ima_mt"), he.Cycle.builtin("nedc"), "torque-split")
    t = r.trajectory
    assert t["mode"].dtype.kind == "U" and "intended_mode" in t and "fallback" in t
    assert t["time_s"][-1] == he.Cycle.builtin("nedc").n_steps - 1
    assert r.to_dict()["fuel_g"] == r.fuel_g
    with pytest.raises(AttributeError):
        r.no_such_field
    pd = pytest.importorskip("pandas")
    df = r.to_pandas()
    assert isinstance(df, pd.DataFrame) and list(df.columns) == list(t)


def test_a_fastsim_yaml_loads_as_its_import():
    """Issue 26: `Vehicle.from_file` takes a FASTSim 3.1 file as every `--vehicle` does."""
    from conftest import REPO

    v = he.Vehicle.from_file(REPO / "data" / "fastsim" / "2012_Ford_Fusion.yaml")
    assert v.name == "2012 Ford Fusion (FASTSim 3.1)" and not v.is_hybrid
