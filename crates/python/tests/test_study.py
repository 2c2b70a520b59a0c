"""`hybrid_ems.study` writes what `cargo xtask study` writes: the same summary rows and files."""

from __future__ import annotations

import json
import os

import pytest

import hybrid_ems as he
from conftest import xtask


def _rows(path):
    with open(path) as f:
        return json.load(f)["rows"]


def test_study_equals_the_cli(tmp_path):
    code, _, err = xtask(["study", "--quick", "--only", "3.1,5.4", "--out", str(tmp_path / "cli")])
    assert code == 0, err
    r = he.study(tmp_path / "py", only="3.1,5.4", quick=True)
    assert os.path.samefile(r.out, tmp_path / "py")
    assert r.ran == 2 and r.kept == 0
    assert r.rows == _rows(tmp_path / "py" / "summary.json") == _rows(tmp_path / "cli" / "summary.json")
    cli_files = sorted(p.relative_to(tmp_path / "cli").as_posix() for p in (tmp_path / "cli").rglob("*"))
    py_files = sorted(p.relative_to(tmp_path / "py").as_posix() for p in (tmp_path / "py").rglob("*"))
    assert py_files == cli_files
    for name in ("csv/conventional_3_1.csv",):
        if (tmp_path / "cli" / name).exists():
            assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()
    with open(tmp_path / "py" / "summary.json") as f:
        settings = json.load(f)["settings"]
    assert settings["program"]["name"] == "hybrid-ems python" and settings["quick"] is True
    row = r[r.rows[0]["id"]]
    assert row == r.rows[0]
    with pytest.raises(KeyError):
        r["no/such/id"]


def test_study_keeps_what_it_did_not_write(tmp_path):
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("a user's file")
    with pytest.raises(he.HybridEmsError, match="notes.txt"):
        he.study(mine, only="3.1", quick=True)
    assert (mine / "notes.txt").read_text() == "a user's file"
    assert sorted(p.name for p in mine.iterdir()) == ["notes.txt"]


def test_an_unknown_experiment_is_refused_naming_it(tmp_path):
    with pytest.raises(he.HybridEmsError, match="9.9"):
        he.study(tmp_path / "s", only="9.9", quick=True)
    assert not (tmp_path / "s").exists()
