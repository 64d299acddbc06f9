"""oilc.sweep, region and locus against the command's files and JSON for the same input."""
import csv

import numpy as np
import pytest

import oilc
from conftest import cli_json, run_cli


def test_sweep_writes_the_commands_bytes(tmp_path):
    grid = dict(waypoints=240, t_iter="0.5:2.4:0.5", kf=0.8, kl=[0.5, 1.0, 1.5])
    r = oilc.sweep(output=tmp_path / "py.csv", **grid)
    run_cli("sweep", "--waypoints", 240, "--t-iter", "0.5:2.4:0.5", "--kf", 0.8, "--kl", "0.5,1.0,1.5", "--quiet",
            "--output", tmp_path / "cli.csv")
    assert (tmp_path / "py.csv").read_bytes() == (tmp_path / "cli.csv").read_bytes()
    assert (tmp_path / "py.csv.json").read_bytes() == (tmp_path / "cli.csv.json").read_bytes()
    assert r.configurations == 12 and r.data["spectral_radius"].shape == (12,)
    np.testing.assert_array_equal(r.axes["kl"], [0.5, 1.0, 1.5])
    # Each row is the spectral radius oilc.eig gives for its configuration.
    for t, kl, rho in zip(r.data["t_iter"], r.data["kl"], r.data["spectral_radius"]):
        assert rho == pytest.approx(oilc.eig(waypoints=240, t_iter=t, kf=0.8, kl=kl, norms=False).spectral_radius,
                                    rel=1e-12)
    # and numpy's eigenvalues of the built matrix, for a row of each k_l
    for t, kl, rho in list(zip(r.data["t_iter"], r.data["kl"], r.data["spectral_radius"]))[::4]:
        A = oilc.iteration_matrix(waypoints=240, t_iter=t, kf=0.8, kl=kl)
        assert rho == pytest.approx(np.max(np.abs(np.linalg.eigvals(A))), rel=1e-9)


def test_sweep_eigenvalue_rows_without_a_file():
    r = oilc.sweep(waypoints=2, t=0.6, kf=0.5, kl=1, eigenvalues=True)
    assert r.sweep_waypoint_duration is True
    ev = r.data["re"] + 1j * r.data["im"]
    np.testing.assert_allclose(np.sort_complex(ev), np.sort_complex(np.linalg.eigvals(
        oilc.iteration_matrix(waypoints=2, t_iter=1.2, kf=0.5, kl=1))), atol=1e-12)


def test_region_is_the_commands_map(tmp_path):
    r = oilc.region(waypoints=240, t_iter=1.2, kf="0:1.5:0.5", kl="-1:2.5:0.5")
    j = cli_json("region", "--waypoints", 240, "--t-iter", 1.2, "--kf", "0:1.5:0.5", "--kl", "-1:2.5:0.5", "--quiet",
                 "--output", tmp_path / "map.csv")
    for key in ("cells", "false_stable_cells", "false_unstable_cells", "kf", "kl", "exact"):
        assert r[key] == j[key]
    assert r.spectral_radius.shape == (4, 8)
    with open(tmp_path / "map.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 32
    for row in rows:
        i = int(np.argmin(np.abs(r.kf_values - float(row["kf"]))))
        k = int(np.argmin(np.abs(r.kl_values - float(row["kl"]))))
        assert r.spectral_radius[i, k] == pytest.approx(float(row["spectral_radius"]), rel=1e-12)
    # Cells against numpy's eigenvalues of the built matrix, and the exact/rule counts by hand.
    false_stable = false_unstable = 0
    for i, kf in enumerate(r.kf_values):
        for k, kl in enumerate(r.kl_values):
            rho = np.max(np.abs(np.linalg.eigvals(oilc.iteration_matrix(waypoints=240, t_iter=1.2, kf=kf, kl=kl))))
            assert r.spectral_radius[i, k] == pytest.approx(rho, rel=1e-9, abs=1e-12)
            rule = abs(kf - kl) < 1
            false_stable += rule and not rho < 1
            false_unstable += (not rule) and rho < 1
    assert (false_stable, false_unstable) == (r["false_stable_cells"], r["false_unstable_cells"])
    # A cell against oilc.eig at the same gains.
    assert r.spectral_radius[2, 3] == pytest.approx(
        oilc.eig(waypoints=240, t_iter=1.2, kf=r.kf_values[2], kl=r.kl_values[3], norms=False).spectral_radius, rel=1e-12)


def test_locus_is_the_commands_branches(tmp_path):
    kw = dict(waypoints=24, t_iter=2.4, kf=1.0, from_=-1.2, to=2.2, steps=35)
    r = oilc.locus(**kw)
    j = cli_json("locus", "--waypoints", 24, "--t-iter", 2.4, "--kf", 1, "--from", -1.2, "--to", 2.2, "--steps", 35,
                 "--output", tmp_path / "locus.csv")
    assert r.method == j["method"]
    assert [c["parameter"] for c in r.crossings] == [c["parameter"] for c in j["crossings"]]
    assert r.branches.shape == (25, r.parameters.size)
    with open(tmp_path / "locus.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    params = list(r.parameters)
    for row in rows[:: max(1, len(rows) // 200)]:
        k = params.index(min(params, key=lambda p: abs(p - float(row[r.over]))))
        z = r.branches[int(row["branch"]), k]
        assert z.real == pytest.approx(float(row["re"]), abs=1e-12) and z.imag == pytest.approx(float(row["im"]), abs=1e-12)
    # The maximum-eigenvalue locus is the spectral radius at each step, by numpy's eigenvalues too;
    # every branch point is an eigenvalue of the built matrix.
    for k in (0, len(params) // 2, len(params) - 1):
        rho = oilc.eig(waypoints=24, t_iter=2.4, kf=1.0, kl=params[k], norms=False).spectral_radius
        assert abs(r.max_eigenvalue[k]) == pytest.approx(rho, rel=1e-9)
        ev = np.linalg.eigvals(oilc.iteration_matrix(waypoints=24, t_iter=2.4, kf=1.0, kl=params[k]))
        assert abs(r.max_eigenvalue[k]) == pytest.approx(np.max(np.abs(ev)), rel=1e-9)
        for z in r.branches[:, k]:
            assert np.min(np.abs(ev - z)) < 1e-8
    # The crossings are where numpy's radius crosses 1.
    from scipy.optimize import brentq
    for c in r.crossings:
        p = c["parameter"]
        root = brentq(lambda kl: np.max(np.abs(np.linalg.eigvals(
            oilc.iteration_matrix(waypoints=24, t_iter=2.4, kf=1.0, kl=kl)))) - 1.0, p - 0.05, p + 0.05, xtol=1e-13)
        assert p == pytest.approx(root, abs=1e-7)
