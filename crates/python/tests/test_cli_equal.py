"""The package's results equal the CLI's JSON (and --trajectory / --out bytes) for the same inputs."""

from __future__ import annotations

import json

import numpy as np
import pytest

import hybrid_ems as he
from conftest import cli_error, cli_json, comparable, xtask

CIVIC = he.Vehicle.preset("civic_ima_mt")
NEDC = he.Cycle.builtin("nedc")


def test_optimize_defaults_equal_the_cli_bit_for_bit(tmp_path):
    csv = tmp_path / "traj.csv"
    cli = cli_json(["optimize", "--trajectory", str(csv)])
    r = he.optimize(CIVIC, NEDC)
    assert comparable(r.to_dict()) == comparable(cli)
    assert r.fuel_g == cli["fuel_g"] and r.soc_end == cli["soc_end"]
    assert r.settings["program"]["name"] == "hybrid-ems python"
    assert r.trajectory_csv() == csv.read_bytes()
    t = r.trajectory
    assert t["soc"].dtype == np.float64 and len(t["soc"]) == NEDC.n_steps
    assert t["soc"][-1] == cli["soc_end"]
    assert t["mode"][0] == "IS" and "engine_speed_rad_s" in t and "motor_w" in t
    assert np.isclose(t["fuel_g_s"].sum(), r.fuel_g, rtol=1e-9)


@pytest.mark.parametrize(
    "args, kwargs",
    [
        (["--model", "VI", "--eta-s", "0.85", "--grid-j", "1000"], dict(model="VI", eta_s=0.85, grid_j=1000)),
        (
            ["--gear", "optimal", "--engine-off", "--set", "auxiliaries=off", "--grid-j", "1000"],
            dict(gear="optimal", engine_off=True, set={"auxiliaries": False}, grid_j=1000),
        ),
        (["--method", "pmp"], dict(method="pmp")),
        (
            ["--engine-state", "--gear-state", "--grid-j", "1000"],
            dict(engine_state=True, gear_state=True, grid_j=1000),
        ),
        (["--model", "III", "--cycle", "ftp75", "--grid-j", "500"], dict(model="III", cycle="ftp75", grid_j=500)),
        (
            ["--vehicle", "prius_ths", "--engine-speed", "optimal", "--grid-j", "1000"],
            dict(vehicle="prius_ths", engine_speed="optimal", grid_j=1000),
        ),
        (["--cycle", "us06", "--best-effort", "--grid-j", "1000"], dict(cycle="us06", best_effort=True, grid_j=1000)),
    ],
)
def test_optimize_options_equal_the_cli(tmp_path, args, kwargs):
    csv = tmp_path / "traj.csv"
    cli = cli_json(["optimize"] + args + ["--trajectory", str(csv)])
    car = he.Vehicle.preset(kwargs.pop("vehicle", "civic_ima_mt"))
    cycle = he.Cycle.builtin(kwargs.pop("cycle", "nedc"))
    r = he.optimize(car, cycle, **kwargs)
    assert comparable(r.to_dict()) == comparable(cli)
    assert r.trajectory_csv() == csv.read_bytes()


@pytest.mark.parametrize(
    "vehicle, controller, extra",
    [
        ("jazz_1.4_mt", None, []),
        ("civic_ima_mt", None, []),
        ("civic_ima_mt", "torque-split-cs", ["--repeat", "2"]),
        ("civic_ima_mt", "honda-ima", ["--engine-off"]),
        ("prius_ths", "ths", []),
        ("jazz_1.4_mt", None, ["--set", "clutch_slip=off"]),
        ("civic_ima_mt", "torque-split", ["--set", "auxiliaries=off"]),
    ],
)
def test_simulate_equals_the_cli(tmp_path, vehicle, controller, extra):
    csv = tmp_path / "traj.csv"
    args = ["simulate", "--vehicle", vehicle, "--cycle", "ftp75", "--trajectory", str(csv)] + extra
    if controller:
        args += ["--controller", controller]
    cli = cli_json(args)
    kw = {}
    if "--repeat" in extra:
        kw["repeat"] = 2
    if "--engine-off" in extra:
        kw["engine_off"] = True
    if "--set" in extra:
        kw["set"] = [extra[extra.index("--set") + 1]]
    r = he.simulate(he.Vehicle.preset(vehicle), he.Cycle.builtin("ftp75"), controller, **kw)
    assert comparable(r.to_dict()) == comparable(cli)
    assert r.trajectory_csv() == csv.read_bytes()


def test_simulate_horizon_s_equals_the_cli(tmp_path):
    path = tmp_path / "h.json"
    path.write_text(
        json.dumps(
            {"type": "horizon_dp", "horizon_s": 10, "grid_j": 1000, "price": {"equivalence_g_per_j": 7.0e-5}}
        )
    )
    csv = tmp_path / "traj.csv"
    base = ["simulate", "--vehicle", "civic_ima_mt", "--cycle", "ece", "--controller", str(path)]
    cli = cli_json(base + ["--horizon-s", "20", "--trajectory", str(csv)])
    r = he.simulate(CIVIC, he.Cycle.builtin("ece"), str(path), horizon_s=20)
    assert comparable(r.to_dict()) == comparable(cli)
    assert r.settings["controller"]["horizon_s"] == 20.0
    assert r.trajectory_csv() == csv.read_bytes()
    # Refused as the CLI refuses it: a horizon for a controller without one, and none given.
    expected = cli_error(["simulate", "--vehicle", "civic_ima_mt", "--cycle", "nedc", "--controller", "power-split", "--horizon-s", "20"])
    with pytest.raises(he.HybridEmsError) as e:
        he.simulate(CIVIC, NEDC, "power-split", horizon_s=20)
    assert str(e.value) == expected and "only a horizon_dp" in expected
    expected = cli_error(["simulate", "--vehicle", "civic_ima_mt", "--cycle", "nedc", "--horizon-s", "20"])
    with pytest.raises(he.HybridEmsError) as e:
        he.simulate(CIVIC, NEDC, horizon_s=20)
    assert str(e.value) == expected


@pytest.mark.parametrize("kind", ["torque-split", "ecms"])
def test_derive_writes_the_cli_controller_and_runs_the_same(tmp_path, kind):
    out = tmp_path / "c.json"
    code, _, err = xtask(["derive", "--kind", kind, "--grid-j", "1000", "--out", str(out)])
    assert code == 0, err
    c = he.derive(CIVIC, NEDC, kind, grid_j=1000)
    assert c.to_json() == out.read_text()
    cli = cli_json(["simulate", "--vehicle", "civic_ima_mt", "--cycle", "ftp75", "--controller", str(out)])
    r = he.simulate(CIVIC, he.Cycle.builtin("ftp75"), str(out))
    assert comparable(r.to_dict()) == comparable(cli)
    # The same controller given as an object: the same run, the settings say so.
    r2 = he.simulate(CIVIC, he.Cycle.builtin("ftp75"), c)
    a, b = comparable(r.to_dict()), comparable(r2.to_dict())
    assert "json" in b["settings"].pop("controller") and a["settings"].pop("controller")
    assert a == b


def test_files_given_by_path_equal_the_cli(tmp_path):
    veh = tmp_path / "car.json"
    veh.write_text(json.dumps(CIVIC.to_dict()))
    trace = tmp_path / "trace.csv"
    rows = ["time_s,speed_m_s"] + [f"{t},{min(t, 30) * 0.5 if t < 60 else max(0.0, 15 - (t - 60) * 0.5)}" for t in range(100)]
    trace.write_text("\n".join(rows) + "\n")
    cli = cli_json(["optimize", "--vehicle", str(veh), "--cycle", str(trace), "--grid-j", "500"])
    r = he.optimize(he.Vehicle.from_file(veh), he.Cycle.from_file(trace), grid_j=500)
    assert comparable(r.to_dict()) == comparable(cli)
    assert r.settings["vehicle"]["file"] == str(veh) and "sha256" in r.settings["cycle"]


def test_kinds_and_schemas_equal_the_cli():
    code, out, _ = xtask(["kinds", "--json"])
    assert code == 0 and he.kinds() == json.loads(out)
    for kind in ["vehicle", "body", "tabulated_engine"]:
        code, out, _ = xtask(["kinds", "--schema", kind, "--json"])
        assert code == 0 and he.schema(kind) == json.loads(out)
    code, out, _ = xtask(["cycles", "--json"])
    assert he.cycles() == json.loads(out)


@pytest.mark.parametrize("kind", ["torque-split", "power-split", "ecms", "a-ecms"])
def test_derive_reports_what_the_cli_prints(kind):
    code, out, err = xtask(["derive", "--kind", kind, "--grid-j", "1000"])
    assert code == 0, err
    c = he.derive(CIVIC, NEDC, kind, grid_j=1000)
    assert c.report + "\n" == out
    if kind.endswith("ecms"):
        assert "DP        fuel" in c.report and "% vs DP" in c.report


def test_the_cost_matrix_export_writes_the_cli_bytes(tmp_path):
    code, _, err = xtask(["optimize", "--grid-j", "1000", "--export-cost-matrix", str(tmp_path / "cli.json")])
    assert code == 0, err
    r = he.optimize(CIVIC, NEDC, grid_j=1000, export_cost_matrix=tmp_path / "py.json")
    assert (tmp_path / "py.json").read_bytes() == (tmp_path / "cli.json").read_bytes()
    assert len(json.loads((tmp_path / "py.json").read_text())["cost"]) == r.grid["n_t"]
    assert [p.name for p in tmp_path.iterdir() if "tmp" in p.name] == []


@pytest.mark.parametrize(
    "args, kwargs",
    [(["--engine-state"], dict(engine_state=True)), (["--method", "pmp"], dict(method="pmp"))],
)
def test_the_cost_matrix_export_is_refused_where_the_cli_refuses_it(tmp_path, args, kwargs):
    expected = cli_error(["optimize", "--export-cost-matrix", str(tmp_path / "c.json")] + args)
    with pytest.raises(he.HybridEmsError) as e:
        he.optimize(CIVIC, NEDC, export_cost_matrix=tmp_path / "c.json", **kwargs)
    assert str(e.value) == expected and not (tmp_path / "c.json").exists()


def notes_of(err: str):
    return [l for l in err.splitlines() if l.startswith(("note: ", "warning: ", "grid: "))]


@pytest.mark.parametrize(
    "args, call",
    [
        (["optimize", "--grid-j", "1000"], lambda c: he.optimize(CIVIC, c, grid_j=1000)),
        (["optimize", "--method", "pmp"], lambda c: he.optimize(CIVIC, c, method="pmp")),
        (["simulate", "--vehicle", "civic_ima_mt", "--controller", "power-split"], lambda c: he.simulate(CIVIC, c, "power-split")),
        (["simulate", "--vehicle", "jazz_1.4_mt"], lambda c: he.simulate(he.Vehicle.preset("jazz_1.4_mt"), c)),
    ],
)
def test_a_trace_of_no_distance_warns_as_the_cli_notes(tmp_path, args, call):
    trace = tmp_path / "idle.csv"
    trace.write_text("time_s,speed_m_s\n" + "".join(f"{t},0\n" for t in range(30)))
    code, out, err = xtask(args + ["--cycle", str(trace), "--json"])
    assert code == 0, err
    expected = notes_of(err)
    assert "note: the trace drives no distance: l/100 km is undefined (null in the JSON)" in expected
    with pytest.warns(he.HybridEmsWarning) as w:
        r = call(he.Cycle.from_file(trace))
    assert [str(x.message) for x in w] == expected
    assert r.fuel_l_per_100km is None and json.loads(out)["fuel_l_per_100km"] is None
