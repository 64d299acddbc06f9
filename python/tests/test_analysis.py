"""oilc.eig, iteration_matrix, boundary, fixed_point and check against `oilc ... --json` for
the same input, and against independent routes (numpy's LAPACK on the same matrix)."""
import numpy as np
import pytest

import oilc
from conftest import SOURCE_DIR, cli_json


def cli_eigenvalues(j):
    return np.array([complex(re, im) for re, im in j["eigenvalues"]])


def numpy_rho(**model):
    """The spectral radius by numpy's LAPACK on the matrix oilc builds (not oilc's eigensolver)."""
    return float(np.max(np.abs(np.linalg.eigvals(oilc.iteration_matrix(**model)))))


def model_keywords(model):
    """The keywords of oilc.iteration_matrix for a command's `model` object (nominal plant)."""
    return dict(waypoints=model["waypoints"], t_iter=model["t_iter"], ds_share=model["ds_share"], b=model["b"],
                kxi=model["kxi"], kf=model["kf_ss"], kf_ds=model["kf_ds"], kl=model["kl_lateral"],
                kl_sagittal=model["kl_sagittal"], turn_angle=model["turn_angle_deg"], mode=model["mode"],
                terminal=model["terminal"])


def numpy_kl_crossing(lo, hi, **model):
    """Where rho(k_l) = 1, by scipy's Brent method on numpy_rho."""
    from scipy.optimize import brentq
    return brentq(lambda kl: numpy_rho(kl=kl, **model) - 1.0, lo, hi, xtol=1e-13)


@pytest.mark.parametrize("kw,flags", [
    (dict(waypoints=240, t_iter=2.4, kf=0.8, kl=1.0), ["--waypoints", 240, "--t-iter", 2.4, "--kf", 0.8, "--kl", 1]),
    (dict(waypoints=24, t_iter=1.2, kf=1.0, kl=1.0, actuation_lag=0.02),
     ["--waypoints", 24, "--t-iter", 1.2, "--kf", 1, "--kl", 1, "--actuation-lag", 0.02]),
    (dict(waypoints=12, kf=1.0, kf_ds=0.5, kl=0.5, kl_sagittal=1.0, mode="commanded", turn_angle=10),
     ["--waypoints", 12, "--kf", 1, "--kf-ds", 0.5, "--kl", 0.5, "--kl-sagittal", 1, "--mode", "commanded",
      "--turn-angle", 10]),
])
def test_eig_is_the_commands_json(kw, flags):
    r = oilc.eig(**kw)
    j = cli_json("eig", *flags)
    assert r.spectral_radius == j["spectral_radius"]
    assert r.method == j["method"] and r.stable == j["stable"]
    assert r.norm2 == j["norm2"] and r.transient_peak == j["transient_peak"]
    assert r.parameters == j["parameters"]
    assert r.eigenvalues.dtype == complex
    np.testing.assert_array_equal(r.eigenvalues, cli_eigenvalues(j))
    # numpy (LAPACK) on the matrix oilc builds: the same spectral radius and 2-norm.
    A = oilc.iteration_matrix(**kw)
    assert A.shape[0] == A.shape[1] == r.eigenvalues.size
    assert np.max(np.abs(np.linalg.eigvals(A))) == pytest.approx(r.spectral_radius, rel=1e-7, abs=1e-9)
    assert np.linalg.norm(A, 2) == pytest.approx(r.norm2, rel=1e-9)


def test_iteration_matrix_dimensions():
    assert oilc.iteration_matrix(waypoints=10).shape == (11, 11)          # n + 1, one axis
    assert oilc.iteration_matrix(waypoints=10, planar=True).shape == (22, 22)  # both axes
    assert oilc.iteration_matrix(waypoints=10, kl_sagittal=0.5).shape == (22, 22)  # per-axis gains: the plane


def test_boundary_is_the_commands_json_and_brackets_rho_equal_one():
    r = oilc.boundary(waypoints=240, t_iter=2.4, kf=1)
    j = cli_json("boundary", "--waypoints", 240, "--t-iter", 2.4, "--kf", 1)
    assert r.intervals == [tuple(i) for i in j["intervals"]]
    assert r.route == j["route"] and r.rule_interval == j["rule_interval"]
    assert len(r.intervals) == 1
    lo, hi = r.intervals[0]
    # The end where numpy's eigenvalues of the built matrix cross 1 (Brent's method).
    assert hi == pytest.approx(numpy_kl_crossing(1.99, 2.0, waypoints=240, t_iter=2.4, kf=1), abs=1e-8)
    # The dense route (shares nothing with the boundary's polynomial) on either side of the end.
    inside = oilc.eig(waypoints=240, t_iter=2.4, kf=1, kl=hi - 1e-6, method="dense", norms=False)
    outside = oilc.eig(waypoints=240, t_iter=2.4, kf=1, kl=hi + 1e-6, method="dense", norms=False)
    assert inside.spectral_radius < 1 < outside.spectral_radius


def test_critical_t_iter_is_the_commands_json():
    r = oilc.boundary(waypoints=240, kf=1, kl=1.97, critical_t_iter=True)
    j = cli_json("boundary", "--waypoints", 240, "--kf", 1, "--kl", 1.97, "--critical-t-iter")
    assert r.critical_t_iter == j["critical_t_iter"]
    np.testing.assert_array_equal(r.crossings, j["crossings"])
    # Each crossing is where numpy's eigenvalues of the built matrix cross 1 in T_iter.
    from scipy.optimize import brentq
    assert len(r.crossings) >= 1
    for c in r.crossings:
        root = brentq(lambda t: numpy_rho(waypoints=240, t_iter=t, kf=1, kl=1.97) - 1.0, c - 1e-4, c + 1e-4,
                      xtol=1e-13)
        assert c == pytest.approx(root, abs=1e-8)
    assert r.critical_t_iter == max(r.crossings)


def test_fixed_point_is_the_commands_json_and_the_routes_agree():
    r = oilc.fixed_point(kf=0.8, kl=1.0, force_lateral=30, simulation=False)
    j = cli_json("fixed-point", "--kf", 0.8, "--kl", 1, "--force-lateral", 30, "--no-simulation", expect=0)
    assert r.lifted == j["lifted"] and r.closed_form == j["closed_form"] and r.converges == j["converges"]
    assert r.closed_form["v_m"] == pytest.approx(r.lifted["v_m"], abs=1e-12)
    diverging = oilc.fixed_point(kf=1.0, kl=2.5, simulation=False)
    assert diverging.converges is False and "diverges" in diverging.note


def test_check_from_a_file_and_from_a_dict_is_the_commands_json():
    path = SOURCE_DIR / "examples" / "toro_gains.yaml"
    r = oilc.check(path, margin=0.05)
    j = cli_json("check", "--gains", path, "--margin", 0.05)
    assert r["pass"] == j["pass"] and r.passed == j["pass"]
    assert r.spectral_radius == j["spectral_radius"] and r.model == j["model"]
    same = oilc.check({"walking": {"t_ss": 0.9, "t_ds": 0.3, "dt_ilc": 0.01, "turn_angle": 0}, "model": {"b": 0.3112, "kxi": 4.0},
                       "learning": {"kf_ss": 1.0, "kf_ds": 0.5, "kl_sagittal": 1.0, "kl_lateral": 0.5,
                                    "mode": "commanded"}}, margin=0.05)
    assert same.spectral_radius == r.spectral_radius and same["pass"] == r["pass"]
    # The model the check reports (for the file: 240 waypoints, k_f 1 / 0.5, k_l 1 / 0.5,
    # commanded), its matrix's radius by numpy, and the verdict that rho < 1 - margin gives.
    assert (r.model["waypoints"], r.model["kf_ds"], r.model["kl_lateral"], r.model["mode"]) == (240, 0.5, 0.5,
                                                                                                 "commanded")
    rho = numpy_rho(**model_keywords(r.model))
    assert r.spectral_radius == pytest.approx(rho, rel=1e-9)
    assert r["pass"] == (rho < 0.95)
    # Dotted keys; gains beyond the boundary fail like `oilc check` (exit 1).
    bad = oilc.check({"learning.kf_ss": 1.0, "learning.kl_lateral": 2.1, "learning.kl_sagittal": 2.1})
    assert bad["pass"] is False and bad.spectral_radius > 1
    assert bad.spectral_radius == pytest.approx(numpy_rho(**model_keywords(bad.model)), rel=1e-9)


def test_boundary_end_by_scipy_root_finding_on_the_dense_route():
    # A second route to the end of the stable interval: Brent's method (scipy) on
    # rho(k_l) - 1 with rho from the dense eigensolver, against the boundary's theta route.
    from scipy.optimize import brentq

    def excess(kl):
        return oilc.eig(waypoints=240, t_iter=1.2, kf=1, kl=kl, method="dense", norms=False).spectral_radius - 1

    hi = oilc.boundary(waypoints=240, t_iter=1.2, kf=1).intervals[0][1]
    assert brentq(excess, 1.5, 2.2, xtol=1e-10) == pytest.approx(hi, abs=1e-7)


def test_defaults_are_the_commands():
    # No arguments: the model the command builds without options.
    assert oilc.eig(norms=False).to_dict()["parameters"] == cli_json("eig", "--no-norms")["parameters"]
    assert oilc.fixed_point(simulation=False).lifted == cli_json("fixed-point", "--no-simulation")["lifted"]
    r = oilc.region(kf="0.5,1", kl="0.5,1")
    assert r.model == cli_json("region", "--kf", "0.5,1", "--kl", "0.5,1", "--quiet")["model"]


def test_eig_reports_what_the_command_adds_to_the_spectrum():
    # The physical transient figures and the rho shift, from the same library function as the CLI.
    d = oilc.eig(waypoints=24, kf=1, kl=0.5).to_dict()
    j = cli_json("eig", "--waypoints", "24", "--kf", "1", "--kl", "0.5")
    for key in ("transient_metrics", "transient_metrics_on_learned_reference", "rho_shift", "model"):
        assert d[key] == j[key], key
    assert d["transient_metrics"]["units"]["offset_amplification"] == "m/m"


@pytest.mark.parametrize("name,value", [
    ("t_iter", 1.8), ("b", 0.35), ("kxi", 3.0), ("mode", "commanded"), ("terminal", "printed"), ("kf_ds", 0.5),
    ("kl_sagittal", 0.7), ("turn_angle", 15.0), ("ds_share", 0.3), ("planar", True), ("mass_error", 0.1),
    ("height_error", 0.02), ("actuation_lag", 0.01), ("measurement", "force-sensor"),
    ("lowpass_cutoff", 20.0), ("sample_time", 0.001), ("q_filter", 2),
])
def test_every_model_keyword_is_the_commands_option(name, value):
    kw = {"waypoints": 12, "kf": 0.9, "kl": 0.8, name: value}
    flags = ["--waypoints", 12, "--kf", 0.9, "--kl", 0.8, "--no-norms"]
    if value is True:
        flags.append("--" + name.replace("_", "-"))
    else:
        flags += ["--" + name.replace("_", "-"), value]
    if name == "lowpass_cutoff":  # the cutoff acts on the dcm-model measurement
        kw["measurement"] = "dcm-model"
        flags += ["--measurement", "dcm-model"]
    r = oilc.eig(norms=False, **kw)
    j = cli_json("eig", *flags)
    assert r.parameters == j["parameters"] and r.spectral_radius == j["spectral_radius"]
    assert r.parameters != oilc.eig(norms=False, waypoints=12, kf=0.9, kl=0.8).parameters  # the keyword took effect
    # numpy's eigenvalues of the matrix built with the same keywords give the same radius.
    assert r.spectral_radius == pytest.approx(numpy_rho(**kw), rel=1e-9, abs=1e-12)


def test_delay_samples_is_the_commands_option():
    r = oilc.eig(norms=False, waypoints=12, kf=0.9, kl=0.8, sample_time=0.001, delay_samples=4)
    j = cli_json("eig", "--waypoints", 12, "--kf", 0.9, "--kl", 0.8, "--sample-time", 0.001, "--delay-samples", 4,
                 "--no-norms")
    assert r.parameters == j["parameters"] and r.spectral_radius == j["spectral_radius"]
    rho = numpy_rho(waypoints=12, kf=0.9, kl=0.8, sample_time=0.001, delay_samples=4)
    assert r.spectral_radius == pytest.approx(rho, rel=1e-9)
    # the delay changes the radius (four samples of the 1 kHz loop)
    assert abs(rho - numpy_rho(waypoints=12, kf=0.9, kl=0.8, sample_time=0.001)) > 1e-6
