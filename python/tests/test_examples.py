"""The examples of docs/python.md and examples/notebook_figure_3_8.py run; docs/library.md shows
the code of examples/consumer/ (which consumer_against_install builds and runs)."""
import os
import re
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR


def code_blocks(path, language):
    text = path.read_text(encoding="utf-8")
    return re.findall(r"```" + language + r"\n(.*?)```", text, flags=re.S)


def test_python_md_examples_run(tmp_path, monkeypatch):
    blocks = code_blocks(SOURCE_DIR / "docs" / "python.md", "python")
    assert len(blocks) >= 3
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    namespace = {}
    for block in blocks:
        exec(compile(block, "docs/python.md", "exec"), namespace)  # one session, as in a notebook


def test_notebook_figure_3_8(tmp_path):
    out = tmp_path / "figure_3_8.png"
    env = dict(os.environ, MPLBACKEND="Agg")
    p = subprocess.run([sys.executable, str(SOURCE_DIR / "examples" / "notebook_figure_3_8.py"), str(out)],
                       capture_output=True, text=True, env=env, timeout=600)
    assert p.returncode == 0, p.stderr
    assert out.stat().st_size > 10000 and out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # It reports where the locus leaves the unit circle (docs/thesis-claims.md: 1.99858), to its six
    # printed decimals where numpy's eigenvalues of the built matrix cross 1 (Brent's method).
    import numpy as np
    from scipy.optimize import brentq
    import oilc
    root = brentq(lambda kl: np.max(np.abs(np.linalg.eigvals(
        oilc.iteration_matrix(waypoints=240, t_iter=2.4, kf=1.0, kl=kl)))) - 1.0, 1.99, 2.0, xtol=1e-13)
    m = re.search(r"leaves the unit circle at k_l = ([0-9.]+)", p.stdout)
    assert m and float(m.group(1)) == pytest.approx(root, abs=6e-7)


def test_library_md_shows_the_consumer():
    consumer = "".join(p.read_text(encoding="utf-8") for p in (SOURCE_DIR / "examples" / "consumer").iterdir())
    blocks = code_blocks(SOURCE_DIR / "docs" / "library.md", "cpp") + code_blocks(SOURCE_DIR / "docs" / "library.md", "cmake")
    assert len(blocks) >= 2
    for block in blocks:
        for line in block.strip().splitlines():
            if line.strip() and not line.strip().startswith("..."):
                assert line.strip() in consumer, f"docs/library.md line not in examples/consumer: {line}"
