"""Helpers: run the CLI (`cargo xtask`, or the binary in HYBRID_EMS_XTASK) on the same inputs."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path
from typing import Any, Dict, List, Tuple

import pytest

REPO = Path(__file__).resolve().parents[3]

# Fields that time the run: never equal between two runs.
TIMINGS = {"cost_seconds", "solve_seconds", "seconds"}


def xtask(args: List[str]) -> Tuple[int, str, str]:
    """(exit code, stdout, stderr) of the CLI, run from the repository root."""
    exe = os.environ.get("HYBRID_EMS_XTASK")
    cmd = [exe] if exe else ["cargo", "xtask"]
    p = subprocess.run(cmd + args, cwd=REPO, capture_output=True, text=True, timeout=600)
    assert "panicked" not in p.stderr, p.stderr
    return p.returncode, p.stdout, p.stderr


def cli_json(args: List[str]) -> Dict[str, Any]:
    code, out, err = xtask(args + ["--json"])
    assert code == 0, err
    return json.loads(out)


def cli_error(args: List[str]) -> str:
    """The CLI's message for a refused input: its `error: ...` line, without the prefix."""
    code, _, err = xtask(args)
    assert code != 0, f"{args} must fail"
    lines = [l for l in err.splitlines() if l.startswith("error: ")]
    assert lines, err
    return lines[-1][len("error: "):]


def comparable(d: Dict[str, Any]) -> Dict[str, Any]:
    """A result without what differs by design: timings, and which program computed it."""
    d = json.loads(json.dumps(d))
    for k in TIMINGS:
        d.pop(k, None)
    d["settings"].pop("program")
    return d


@pytest.fixture(scope="session")
def repo() -> Path:
    return REPO
