"""Shared helpers of the pytest suite: the `oilc` program (OILC_BINARY, set by ctest) and the
source tree (OILC_SOURCE_DIR), so that every function is compared with the command's JSON."""
import json
import os
import subprocess
from pathlib import Path

import pytest

SOURCE_DIR = Path(os.environ.get("OILC_SOURCE_DIR", Path(__file__).resolve().parents[2]))
BINARY = os.environ.get("OILC_BINARY", str(SOURCE_DIR / "build" / "oilc"))


def run_cli(*args, expect=0):
    """Runs `oilc ARGS`; returns the completed process (exit status checked)."""
    p = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True, timeout=600)
    assert p.returncode == expect, f"oilc {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}"
    return p


def cli_json(*args, expect=0):
    return json.loads(run_cli(*args, "--json", expect=expect).stdout)


@pytest.fixture
def source_dir():
    return SOURCE_DIR
