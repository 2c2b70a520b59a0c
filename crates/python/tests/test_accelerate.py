"""`hybrid_ems.accelerate` equals `cargo xtask accelerate`: its `--json` (settings aside from
`program`), its per-step CSV byte for byte, and its errors."""

from __future__ import annotations

import csv
import io

import numpy as np
import pytest

import hybrid_ems as he
from conftest import cli_error, cli_json, xtask


def comparable(d):
    d = dict(d)
    d["settings"] = {k: v for k, v in d["settings"].items() if k != "program"}
    return d


@pytest.mark.parametrize(
    "vehicle, args, kwargs",
    [
        ("civic_ima_mt", [], {}),
        ("prius_ths", ["--dt-s", "0.05", "--top-speed-m-s", "30"], dict(dt_s=0.05, top_speed_m_s=30.0)),
        ("civic_cvt_conventional", [], {}),
    ],
)
def test_accelerate_equals_the_cli(tmp_path, vehicle, args, kwargs):
    base = ["accelerate", "--vehicle", vehicle] + args
    cli = cli_json(base)
    code, _, err = xtask(base + ["--out", str(tmp_path / "o")])
    assert code == 0, err
    cli_csv = (tmp_path / "o" / "csv" / "accelerate.csv").read_bytes()
    r = he.accelerate(he.Vehicle.preset(vehicle), **kwargs)
    assert comparable(r.to_dict()) == comparable(cli)
    assert r.settings["program"]["name"] == "hybrid-ems python"
    assert r.trajectory_csv() == cli_csv
    assert r.time_0_100_s == cli.get("time_0_100_s") and r.top_speed_m_s == cli["top_speed_m_s"]
    assert r.distance_0_100_m == cli.get("distance_0_100_m") and r.end == cli["end"]
    rows = list(csv.reader(io.StringIO(cli_csv.decode())))
    t = r.trajectory
    assert list(t) == rows[0]
    for i, name in enumerate(rows[0]):
        cells = [row[i] for row in rows[1:]]
        if name in ("clutch", "limits", "next_limit"):
            assert t[name].tolist() == cells
        else:
            # An empty cell (no SOC on a conventional car) is NaN in the table, as documented.
            want = np.array([float(c) if c != "" else np.nan for c in cells])
            assert t[name].dtype == np.float64
            np.testing.assert_array_equal(t[name], want)
    assert t["time_s"][-1] == cli["steps"][-1]["time_s"]


def test_to_pandas_holds_the_trajectory():
    pd = pytest.importorskip("pandas")
    r = he.accelerate(he.Vehicle.preset("prius_ths"))
    df = r.to_pandas()
    assert list(df.columns) == list(r.trajectory) and len(df) == len(r.steps)
    assert (df["engine_w"].to_numpy() == r.trajectory["engine_w"]).all()


def test_a_run_that_never_reaches_100_km_h_has_no_0_100_numbers():
    cli = cli_json(["accelerate", "--vehicle", "civic_ima_mt", "--top-speed-m-s", "20"])
    r = he.accelerate(he.Vehicle.preset("civic_ima_mt"), top_speed_m_s=20)
    assert "time_0_100_s" not in cli and r.time_0_100_s is None and r.distance_0_100_m is None
    assert r.top_speed_m_s == cli["top_speed_m_s"] and r.top_speed_m_s < 100 / 3.6


@pytest.mark.parametrize("args, kwargs", [(["--dt-s", "5"], dict(dt_s=5)), (["--top-speed-m-s", "nan"], dict(top_speed_m_s=float("nan")))])
def test_bad_settings_are_refused_with_the_cli_message(args, kwargs):
    expected = cli_error(["accelerate", "--vehicle", "civic_ima_mt"] + args)
    with pytest.raises(he.HybridEmsError) as e:
        he.accelerate(he.Vehicle.preset("civic_ima_mt"), **kwargs)
    assert str(e.value) == expected
