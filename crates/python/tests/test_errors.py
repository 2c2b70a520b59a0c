"""Every error class of the loaders and the options reaches Python as HybridEmsError (a
ValueError) carrying the CLI's message: never a crash, never a panic."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import hybrid_ems as he
from conftest import REPO, cli_error

CIVIC_TEXT = (REPO / "vehicles" / "civic_ima_mt.json").read_text()


def civic() -> dict:
    return json.loads(CIVIC_TEXT)


def huge_engine() -> dict:
    n = 20_000
    bps = list(range(1, n + 1))
    return {
        "type": "tabulated_engine",
        "speed_breakpoints_rad_s": bps,
        "torque_breakpoints_nm": bps,
        "fuel_map_g_s": [[0.1]] * n,
        "wot_torque_nm": [100, 100],
        "drag_torque_nm": [10, 12],
        "inertia_kg_m2": 0.1,
        "idle_speed_rad_s": 100,
    }


def with_(path: str, value) -> str:
    v = civic()
    *head, last = path.split(".")
    obj = v
    for k in head:
        obj = obj[k]
    if value is DELETE:
        del obj[last]
    else:
        obj[last] = value
    return json.dumps(v)


DELETE = object()

VEHICLE_FILES = {
    "bad_json": "{ \"name\": \"x\", ",
    "unknown_type": with_("engine", {"type": "warp_engine"}),
    "missing_field": with_("body.mass_kg", DELETE),
    "extra_field": with_("body.colour", "red"),
    "trailing_content": CIVIC_TEXT + "\nx",
    "non_finite": CIVIC_TEXT.replace('"mass_kg": 1189.0', '"mass_kg": 1e999'),
    "nan_token": CIVIC_TEXT.replace('"mass_kg": 1189.0', '"mass_kg": NaN'),
    "out_of_range": with_("battery.max_charge_power_w", 1e13),
    "huge_table": with_("engine", huge_engine()),
}


@pytest.mark.parametrize("case", sorted(VEHICLE_FILES))
def test_a_bad_vehicle_file_raises_the_cli_message(tmp_path, case):
    path = tmp_path / f"{case}.json"
    path.write_text(VEHICLE_FILES[case])
    assert VEHICLE_FILES[case] != CIVIC_TEXT
    expected = cli_error(["optimize", "--vehicle", str(path)])
    with pytest.raises(he.HybridEmsError) as e:
        he.Vehicle.load(str(path))
    assert str(e.value) == expected
    assert isinstance(e.value, ValueError)
    with pytest.raises(he.HybridEmsError):
        he.Vehicle.from_file(path)


def test_a_dict_with_nan_or_an_unknown_field_raises():
    v = civic()
    v["body"]["mass_kg"] = float("nan")
    with pytest.raises(he.HybridEmsError, match="body"):
        he.Vehicle.from_dict(v)
    v = civic()
    v["body"]["colour"] = "red"
    with pytest.raises(he.HybridEmsError, match="unknown field `colour`"):
        he.Vehicle.from_dict(v)


def test_huge_files_and_unknown_names_raise_the_cli_message():
    for args, call in [
        (["optimize", "--vehicle", "/dev/zero"], lambda: he.Vehicle.load("/dev/zero")),
        (["optimize", "--vehicle", "no_such_car"], lambda: he.Vehicle.load("no_such_car")),
        (["optimize", "--cycle", "/dev/zero"], lambda: he.Cycle.load("/dev/zero")),
        (["optimize", "--cycle", "no_such_cycle"], lambda: he.Cycle.load("no_such_cycle")),
    ]:
        expected = cli_error(args)
        with pytest.raises(he.HybridEmsError) as e:
            call()
        assert str(e.value) == expected


def write_trace(tmp_path: Path, name: str, rows) -> str:
    p = tmp_path / name
    p.write_text("time_s,speed_m_s\n" + "".join(f"{t},{v}\n" for t, v in rows))
    return str(p)


def test_bad_traces_raise_the_cli_message(tmp_path):
    jerk = write_trace(tmp_path, "jerk.csv", [(0, 0), (1, 0), (2, 30), (3, 30)])
    extra = tmp_path / "extra.csv"
    extra.write_text("time_s,speed_m_s\n0,0\n1,1,7\n2,0\n")
    for path in [jerk, str(extra)]:
        expected = cli_error(["simulate", "--vehicle", "jazz_1.4_mt", "--cycle", path])
        with pytest.raises(he.HybridEmsError) as e:
            he.Cycle.from_file(path)
        assert str(e.value) == expected


def test_arrays_refuse_non_finite_values_and_jumps():
    with pytest.raises(he.HybridEmsError, match=r"speed_m_s\[1\]: NaN is not a finite number"):
        he.Cycle.from_arrays([0, 1, 2], [0, float("nan"), 0])
    with pytest.raises(he.HybridEmsError, match="5 m/s"):
        he.Cycle.from_arrays([0, 1, 2], [0, 30, 0])


def test_an_infeasible_cycle_raises_the_cli_message(tmp_path):
    speeds, v = [], 0.0
    for t in range(60):
        speeds.append((t, v))
        v = min(v + 4.5, 70.0)
    path = write_trace(tmp_path, "fast.csv", speeds)
    car, cycle = he.Vehicle.preset("civic_ima_mt"), he.Cycle.from_file(path)
    for args, call in [
        (["optimize", "--cycle", path], lambda: he.optimize(car, cycle)),
        (
            ["simulate", "--vehicle", "civic_ima_mt", "--cycle", path, "--controller", "torque-split"],
            lambda: he.simulate(car, cycle, "torque-split"),
        ),
    ]:
        expected = cli_error(args)
        assert "exceeds WOT" in expected
        with pytest.raises(he.HybridEmsError) as e:
            call()
        assert str(e.value) == expected


OPTION_CASES = [
    (["optimize", "--model", "XII"], dict(model="XII")),
    (["optimize", "--grid-j", "0"], dict(grid_j=0)),
    (["optimize", "--eta-s", "0.9"], dict(eta_s=0.9)),
    (["optimize", "--model", "VI"], dict(model="VI")),
    (["optimize", "--set", "warp=on"], dict(set=["warp=on"])),
    (["optimize", "--set", "ber=maybe"], dict(set=["ber=maybe"])),
    (["optimize", "--gear", "fifth"], dict(gear="fifth")),
    (["optimize", "--method", "pmp", "--grid-j", "50"], dict(method="pmp", grid_j=50)),
    (["optimize", "--soc-tol", "0.01"], dict(soc_tol=0.01)),
    (["optimize", "--method", "simplex"], dict(method="simplex")),
    (["optimize", "--engine-speed", "optimal"], dict(engine_speed="optimal")),
]


@pytest.mark.parametrize("args, kwargs", OPTION_CASES)
def test_bad_optimize_options_raise_the_cli_message(args, kwargs):
    expected = cli_error(args)
    with pytest.raises(he.HybridEmsError) as e:
        he.optimize(he.Vehicle.preset("civic_ima_mt"), he.Cycle.builtin("nedc"), **kwargs)
    assert str(e.value) == expected


def test_a_grid_past_the_memory_limit_is_refused_before_allocating(tmp_path):
    v = civic()
    v["battery"]["max_charge_power_w"] = 4e6
    path = tmp_path / "4mw.json"
    path.write_text(json.dumps(v))
    expected = cli_error(["optimize", "--vehicle", str(path), "--grid-j", "1"])
    assert "choose a coarser grid_j" in expected
    with pytest.raises(he.HybridEmsError) as e:
        he.optimize(he.Vehicle.from_file(path), he.Cycle.builtin("nedc"), grid_j=1)
    assert str(e.value) == expected


def test_bad_simulate_and_derive_options_raise_the_cli_message(tmp_path):
    car, nedc = he.Vehicle.preset("civic_ima_mt"), he.Cycle.builtin("nedc")
    base = ["--vehicle", "civic_ima_mt", "--cycle", "nedc"]
    bad = tmp_path / "c.json"
    bad.write_text('{"type": "ecms", "equivalence_g_per_j": -1}')
    for args, call in [
        (["simulate"] + base + ["--engine-off"], lambda: he.simulate(car, nedc, engine_off=True)),
        (["simulate"] + base + ["--controller", "torque-split", "--repeat", "0"], lambda: he.simulate(car, nedc, "torque-split", repeat=0)),
        (["simulate"] + base + ["--controller", "warp"], lambda: he.simulate(car, nedc, "warp")),
        (["simulate"] + base + ["--controller", str(bad)], lambda: he.simulate(car, nedc, str(bad))),
        (["simulate"] + base + ["--controller", "ecms", "--model", "VI"], lambda: he.simulate(car, nedc, "ecms", model="VI")),
        (["derive", "--kind", "fuzzy"], lambda: he.derive(car, nedc, "fuzzy")),
        (["derive", "--grid-j=-5"], lambda: he.derive(car, nedc, grid_j=-5)),
    ]:
        expected = cli_error(args)
        with pytest.raises(he.HybridEmsError) as e:
            call()
        assert str(e.value) == expected, args


def test_a_bad_controller_dict_raises():
    with pytest.raises(he.HybridEmsError, match="unknown variant|ecms"):
        he.simulate(he.Vehicle.preset("civic_ima_mt"), he.Cycle.builtin("nedc"), {"type": "nonsense"})


def test_unknown_kinds_raise_the_cli_message():
    expected = cli_error(["kinds", "--schema", "warp_drive"])
    with pytest.raises(he.HybridEmsError) as e:
        he.schema("warp_drive")
    assert str(e.value) == expected


def test_odd_values_warn_and_run(tmp_path):
    v = civic()
    v["body"]["mass_kg"] = 250.0
    with pytest.warns(he.HybridEmsWarning, match="body.mass_kg"):
        car = he.Vehicle.from_dict(v)
    assert any("body.mass_kg" in w for w in car.validate())
