"""Issue 24: the package writes files by the CLI's rules (`crates/outputs`): an output may not
land on a file the run read (the vehicle file, a part file it names, the trace), a sweep's `out`
may not hold its sweep file, a sweep refuses another command's folder naming that command, and
a file is replaced whole or written into (a FIFO stays a FIFO)."""

from __future__ import annotations

import json
import os
import shutil
import stat
import threading

import pytest

import hybrid_ems as he
from conftest import REPO, cli_error, xtask

ECE = he.Cycle.builtin("ece")
EXAMPLE = "sweeps/example.json"


def civic_file(path):
    shutil.copy(REPO / "vehicles" / "civic_ima_mt.json", path)
    return path


def test_the_cost_matrix_may_not_overwrite_a_file_the_run_read(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    v = he.Vehicle.from_file(civic_file(tmp_path / "v.json"))
    before = (tmp_path / "v.json").read_bytes()
    with pytest.raises(he.HybridEmsError, match="is the same file as vehicle") as e:
        he.optimize(v, ECE, grid_j=1000, export_cost_matrix="v.json")
    assert "export_cost_matrix=v.json" in str(e.value) and "nothing was written" in str(e.value)
    # Through a hard link, and after a chdir: the vehicle's path was resolved when it was read.
    os.link(tmp_path / "v.json", tmp_path / "h.json")
    (tmp_path / "elsewhere").mkdir()
    monkeypatch.chdir(tmp_path / "elsewhere")
    with pytest.raises(he.HybridEmsError, match="same file"):
        he.optimize(v, ECE, grid_j=1000, export_cost_matrix=tmp_path / "h.json")
    assert (tmp_path / "v.json").read_bytes() == before
    # The trace, and a part file the vehicle names.
    rows = "".join(f"{t},{min(t, 10, 30 - t)}\n" for t in range(31))
    (tmp_path / "c.csv").write_text("time_s,speed_m_s\n" + rows)
    c = he.Cycle.from_file(tmp_path / "c.csv")
    with pytest.raises(he.HybridEmsError, match="same file as cycle"):
        he.optimize(he.Vehicle.preset("civic_ima_mt"), c, export_cost_matrix=tmp_path / "c.csv")
    d = json.loads(before)
    (tmp_path / "e.json").write_text(json.dumps(d["engine"]))
    d["engine"] = {"part": "e.json"}
    (tmp_path / "p.json").write_text(json.dumps(d))
    p = he.Vehicle.from_file(tmp_path / "p.json")
    with pytest.raises(he.HybridEmsError, match="part `engine` of vehicle"):
        he.optimize(p, ECE, export_cost_matrix=tmp_path / "e.json")
    assert [x.name for x in tmp_path.iterdir() if "-hybrid-ems-" in x.name] == []


def test_the_cost_matrix_is_written_into_a_fifo_not_over_it(tmp_path):
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    got = {}
    reader = threading.Thread(target=lambda: got.setdefault("text", fifo.read_text()), daemon=True)
    reader.start()
    he.optimize(he.Vehicle.preset("civic_ima_mt"), ECE, grid_j=1000, export_cost_matrix=fifo)
    reader.join(timeout=60)
    assert "text" in got, "nothing was written into the FIFO"
    assert json.loads(got["text"])["cost"]
    assert stat.S_ISFIFO(os.stat(fifo).st_mode), "the FIFO must stay a FIFO"


def test_a_sweep_refuses_an_out_holding_its_file_and_another_command_s_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "W").mkdir()
    shutil.copy(REPO / EXAMPLE, tmp_path / "W" / "spec.json")
    with pytest.raises(he.HybridEmsError, match="out=W holds the sweep file W/spec.json"):
        he.sweep("W/spec.json", out="W")
    assert [x.name for x in (tmp_path / "W").iterdir()] == ["spec.json"]
    study = tmp_path / "S"
    code, _, err = xtask(["study", "--quick", "--only", "3.1", "--out", str(study)])
    assert code == 0, err
    monkeypatch.chdir(REPO)
    expected = cli_error(["sweep", EXAMPLE, "--out", str(study)])
    with pytest.raises(he.HybridEmsError, match="written by `study`") as e:
        he.sweep(EXAMPLE, out=study)
    assert str(e.value) == expected
    assert (study / "REPORT.md").is_file() and not (study / "designs").exists()


def test_a_controller_is_saved_whole(tmp_path):
    c = he.Controller.from_dict({"type": "ecms", "equivalence_g_per_j": 7.1e-5})
    (tmp_path / "c.json").write_text("old")
    c.save(tmp_path / "c.json")
    assert json.loads((tmp_path / "c.json").read_text())["type"] == "ecms"
    assert [x.name for x in tmp_path.iterdir()] == ["c.json"]
