"""`hybrid_ems.sweep` writes what `cargo xtask sweep` writes (the tables equal but for the
timing columns, settings.json byte for byte), takes a dict as well as a file, shards and
resumes as the CLI does, refuses what the CLI refuses with its message, and stops between
designs on Ctrl-C."""

from __future__ import annotations

import csv
import io
import json
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import hybrid_ems as he
from conftest import REPO, TIMINGS, cli_error, xtask

EXAMPLE = "sweeps/example.json"


def untimed_csv(data: bytes):
    rows = list(csv.reader(io.StringIO(data.decode())))
    skip = [h in TIMINGS for h in rows[0]]
    return rows[:1] + [[("" if s else c) for c, s in zip(r, skip)] for r in rows[1:]]


def untimed_rows(jsonl: bytes):
    rows = [json.loads(l) for l in jsonl.splitlines() if l]
    for r in rows:
        for k in TIMINGS:
            r.pop(k)
    return rows


def cli_sweep(args, out):
    code, _, err = xtask(["sweep"] + args + ["--out", str(out)])
    assert code == 0, err
    return out


def test_a_sweep_file_gives_the_cli_tables(tmp_path, monkeypatch):
    cli = cli_sweep([EXAMPLE], tmp_path / "cli")
    monkeypatch.chdir(REPO)  # the file as the CLI was given it: settings name it so
    r = he.sweep(EXAMPLE, out=tmp_path / "py")
    py = tmp_path / "py"
    assert r.out == str(py) and (r.designs, r.ran, r.resumed, len(r)) == (9, 9, 0, 18)
    assert (py / "settings.json").read_bytes() == (cli / "settings.json").read_bytes()
    assert (py / ".hybrid-ems-sweep.json").read_bytes() == (cli / ".hybrid-ems-sweep.json").read_bytes()
    assert untimed_csv(r.results_csv()) == untimed_csv((cli / "results.csv").read_bytes())
    assert r.results_csv() == (py / "results.csv").read_bytes()
    assert untimed_rows(r.results_jsonl()) == untimed_rows((cli / "results.jsonl").read_bytes())
    assert sorted(p.name for p in (py / "designs").iterdir()) == sorted(p.name for p in (cli / "designs").iterdir())
    # The numpy columns are the CSV's cells, as numbers where they are numbers.
    cells = untimed_csv((cli / "results.csv").read_bytes())
    head, body = cells[0], cells[1:]
    col = lambda name: [row[head.index(name)] for row in body]
    t = r.table
    # Every column has its own name (an axis may not take a result column's).
    assert len(set(head)) == len(head)
    assert list(t) == head
    num = lambda cells: np.array([float(x) if x else np.nan for x in cells])
    assert np.array_equal(t["motor_rated_w"], num(col("motor_rated_w")))
    assert np.array_equal(t["motor_power_w"], num(col("motor_power_w")), equal_nan=True)
    assert t["design"].dtype == np.int64 and t["design"].tolist() == [int(x) for x in col("design")]
    fuel = num(col("fuel_g"))
    assert np.array_equal(t["fuel_g"], fuel, equal_nan=True)
    assert t["status"].tolist() == col("status")
    # Empty cells (a DP row has no fallback count) are NaN in the numpy column.
    assert "" in col("fallback_steps")
    assert np.array_equal(t["fallback_steps"], num(col("fallback_steps")), equal_nan=True)
    assert t["soc_min_hit"].dtype == bool and t["soc_min_hit"].tolist() == [x == "true" for x in col("soc_min_hit")]
    assert [row["fuel_g"] for row in r.rows] == [None if np.isnan(x) else x for x in fuel]
    assert r.settings["sweep_file"] == EXAMPLE and r.settings["program"]["name"] == "hybrid-ems sweep"


def test_to_pandas_has_the_columns_pandas_reads_from_the_cli_file(tmp_path):
    pd = pytest.importorskip("pandas")
    cli = cli_sweep([EXAMPLE], tmp_path / "cli")
    r = he.sweep(json.loads((REPO / EXAMPLE).read_text()))
    df = r.to_pandas()
    assert list(df.columns) == list(pd.read_csv(cli / "results.csv").columns) and len(df) == 18


def test_a_dict_runs_as_its_file_and_without_out_leaves_nothing(tmp_path, monkeypatch):
    cli = cli_sweep([EXAMPLE], tmp_path / "cli")
    spec = json.loads((REPO / EXAMPLE).read_text())
    monkeypatch.chdir(tmp_path)
    before = set(tmp_path.iterdir())
    r = he.sweep(spec)
    assert r.out is None and set(tmp_path.iterdir()) == before
    assert untimed_csv(r.results_csv()) == untimed_csv((cli / "results.csv").read_bytes())
    s = json.loads((cli / "settings.json").read_text())
    assert r.settings["sweep_file"] == "dict" and r.settings["fingerprint"] == s["fingerprint"]


def test_a_shard_equals_the_cli_shard_and_a_rerun_resumes(tmp_path, monkeypatch):
    cli = cli_sweep([EXAMPLE, "--shard", "2/3"], tmp_path / "cli")
    monkeypatch.chdir(REPO)
    r = he.sweep(EXAMPLE, tmp_path / "py", shard="2/3")
    assert (r.designs, r.ran) == (3, 3) and r.table["design"].tolist() == [1, 1, 4, 4, 7, 7]
    assert untimed_csv(r.results_csv()) == untimed_csv((cli / "results.csv").read_bytes())
    again = he.sweep(EXAMPLE, tmp_path / "py", shard="2/3")
    assert (again.ran, again.resumed) == (0, 3) and again.results_csv() == r.results_csv()
    # The CLI's merge takes the package's shards.
    for k in ["1/3", "3/3"]:
        he.sweep(EXAMPLE, tmp_path / f"py{k[0]}", shard=k)
    code, _, err = xtask(["sweep", "merge", "--out", str(tmp_path / "m"), str(tmp_path / "py1"), str(tmp_path / "py"), str(tmp_path / "py3")])
    assert code == 0, err
    whole = cli_sweep([EXAMPLE], tmp_path / "whole")
    assert untimed_csv((tmp_path / "m" / "results.csv").read_bytes()) == untimed_csv((whole / "results.csv").read_bytes())


@pytest.mark.parametrize(
    "edit",
    [
        lambda s: s["axes"][0].update(path="/motor/no_such_field"),
        lambda s: s["axes"][1].update(values=[10, -5]),
        lambda s: s.update(cycles=["no_such_cycle"]),
        lambda s: s["methods"][0].update(grid_j=0),
        lambda s: s.update(colour="red"),
    ],
)
def test_a_bad_sweep_is_refused_with_the_cli_message(tmp_path, edit):
    spec = json.loads((REPO / EXAMPLE).read_text())
    edit(spec)
    f = tmp_path / "bad.json"
    f.write_text(json.dumps(spec))
    expected = cli_error(["sweep", str(f), "--out", str(tmp_path / "o")])
    with pytest.raises(he.HybridEmsError) as e:
        he.sweep(str(f), tmp_path / "o")
    assert str(e.value) == expected
    assert not (tmp_path / "o").exists()


def test_a_foreign_directory_and_a_bad_shard_are_refused_as_by_the_cli(tmp_path, monkeypatch):
    monkeypatch.chdir(REPO)
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "thesis.docx").write_bytes(b"mine")
    expected = cli_error(["sweep", EXAMPLE, "--out", str(mine)])
    with pytest.raises(he.HybridEmsError, match="did not write") as e:
        he.sweep(EXAMPLE, mine)
    assert str(e.value) == expected and (mine / "thesis.docx").read_bytes() == b"mine"
    expected = cli_error(["sweep", EXAMPLE, "--shard", "4/3", "--out", str(tmp_path / "s")])
    with pytest.raises(he.HybridEmsError) as e:
        he.sweep(EXAMPLE, tmp_path / "s", shard="4/3")
    assert str(e.value) == expected


CHILD = r"""
import os, sys, time, hybrid_ems as he
out = sys.argv[1]
spec = {
    "name": "long", "vehicle": "civic_ima_mt",
    "axes": [{"name": "motor_rated_w", "path": "/motor", "op": "motor_power",
              "range": {"from": 8000, "to": 12000, "count": 40}}],
    "cycles": ["nedc"], "methods": [{"type": "dp", "grid_j": 100}],
}
print("ready", flush=True)
t = time.perf_counter()
try:
    he.sweep(spec, out)
except KeyboardInterrupt:
    print(f"interrupted after {time.perf_counter() - t:.2f}", flush=True)
    kept = len(os.listdir(os.path.join(out, "designs")))
    print("kept", kept, "tables", os.path.exists(os.path.join(out, "results.csv")), flush=True)
    r = he.sweep(spec, out)
    print("resumed", r.resumed, "ran", r.ran, flush=True)
    sys.exit(0)
print("finished", flush=True)
sys.exit(3)
"""


def test_ctrl_c_stops_a_sweep_between_designs_and_a_rerun_resumes(tmp_path):
    out = tmp_path / "out"
    p = subprocess.Popen([sys.executable, "-c", CHILD, str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "ready"
    # 40 DP solves at 100 J take several seconds on 2 cores; stop once a few are written.
    deadline = time.perf_counter() + 60
    while not (out / "designs").exists() or len(list((out / "designs").iterdir())) < 2:
        assert time.perf_counter() < deadline and p.poll() is None
        time.sleep(0.05)
    p.send_signal(signal.SIGINT)
    stdout, err = p.communicate(timeout=120)
    assert p.returncode == 0, (stdout, err)
    lines = dict(l.split(" ", 1) for l in stdout.splitlines())
    kept = int(lines["kept"].split()[0])
    assert 2 <= kept < 40 and lines["kept"].endswith("tables False"), stdout
    resumed, ran = int(lines["resumed"].split()[0]), int(lines["resumed"].split()[2])
    assert resumed == kept and resumed + ran == 40, stdout
    assert not [f for f in out.rglob("*") if "tmp" in f.name], list(out.rglob("*"))
    assert "panicked" not in err, err
