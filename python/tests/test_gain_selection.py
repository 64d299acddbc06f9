"""The gain-selection functions (check, robust, tune, noise, frequency, fit, region) against
`oilc ... --json` for the same arguments and against routes that share nothing with the
library's: numpy's eigenvalues of the matrix oilc.iteration_matrix builds, scipy's minimiser,
closed forms, the known truth of a simulated log."""
import inspect
import re

import numpy as np
import pytest

import oilc
from conftest import SOURCE_DIR, cli_json, run_cli

GAINS = SOURCE_DIR / "examples" / "toro_gains.yaml"
UNCERTAIN = SOURCE_DIR / "examples" / "toro_gains_uncertain.yaml"
LAGGED = SOURCE_DIR / "examples" / "toro_lateral_lag.yaml"  # constant k_f, a lag: the polynomial routes


def numpy_rho(**model):
    """The spectral radius by numpy's LAPACK on the matrix oilc builds (not oilc's eigensolver)."""
    return float(np.max(np.abs(np.linalg.eigvals(oilc.iteration_matrix(**model)))))


def assert_same_as_json(r, j):
    """Every field of the command's JSON in the result: equal, an array equal to the JSON's list."""
    for key, value in j.items():
        if isinstance(r[key], np.ndarray):
            if r[key].dtype == complex:
                value = [complex(re, im) for re, im in value]
            np.testing.assert_array_equal(r[key], value, err_msg=key)
        else:
            assert r[key] == value, key


def file_model(model, **plant):
    """The keywords of oilc.iteration_matrix for a command's `model` object (its plant too), with
    the plant errors `plant` instead of the model's."""
    kw = dict(waypoints=model["waypoints"], t_iter=model["t_iter"], ds_share=model["ds_share"], b=model["b"],
              kxi=model["kxi"], kf=model["kf_ss"], kf_ds=model["kf_ds"], kl=model["kl_lateral"],
              kl_sagittal=model["kl_sagittal"], turn_angle=model["turn_angle_deg"], mode=model["mode"],
              terminal=model["terminal"])
    for key in ("mass_error", "height_error", "actuation_lag", "delay_samples", "measurement", "sample_time"):
        kw[key] = model[key]
    kw.update(plant)
    return kw


# ---- the signatures, the namespace, the errors -------------------------------------------

FUNCTIONS = [oilc.eig, oilc.iteration_matrix, oilc.boundary, oilc.sweep, oilc.region, oilc.locus,
             oilc.fixed_point, oilc.check, oilc.robust, oilc.tune, oilc.noise, oilc.frequency, oilc.fit]


@pytest.mark.parametrize("function", FUNCTIONS, ids=lambda f: f.__name__)
def test_signatures_name_every_keyword(function):
    parameters = inspect.signature(function).parameters.values()
    assert not any(p.kind is inspect.Parameter.VAR_KEYWORD for p in parameters)  # no **model
    keywords = [p for p in parameters if p.kind is inspect.Parameter.KEYWORD_ONLY]
    assert len(keywords) >= 8
    with pytest.raises(TypeError, match="t_itre"):
        function(**{"t_itre": 1})  # an unknown keyword, as for any Python function


def help_defaults(command):
    """The defaults `oilc COMMAND --help` shows: flag -> text ("--kl-range TEXT=0.05:2.5")."""
    text = run_cli(command, "--help").stdout
    return dict(re.findall(r"^\s+(--[a-z0-9-]+)\s+[A-Z:]+(?: in \[[^\]]*\])?=(\S+)", text, flags=re.M))


def help_choices(command):
    """The choice options `oilc COMMAND --help` shows: flag -> (choices, default or None)
    ("--route TEXT:{auto,dense,iterative}=auto")."""
    text = run_cli(command, "--help").stdout
    found = re.findall(r"^\s+(--[a-z0-9-]+)\s+TEXT:\{([^}]*)\}(?:=(\S+))?", text, flags=re.M)
    return {flag: (tuple(choices.split(",")), default or None) for flag, choices, default in found}


def help_switches(command):
    """The switches `oilc COMMAND --help` shows, the options without a value ("--no-norms")."""
    text = run_cli(command, "--help").stdout
    return set(re.findall(r"^\s+(--[a-z0-9-]+)(?!\s+[A-Z]+\b)(?=\s|$)", text, flags=re.M))


@pytest.mark.parametrize("function,command", [
    (oilc.eig, "eig"), (oilc.region, "region"), (oilc.check, "check"), (oilc.robust, "robust"),
    (oilc.tune, "tune"), (oilc.noise, "noise"), (oilc.frequency, "frequency"), (oilc.fit, "fit"),
    (oilc.boundary, "boundary"), (oilc.locus, "locus"), (oilc.fixed_point, "fixed-point"), (oilc.sweep, "sweep"),
], ids=lambda x: x if isinstance(x, str) else x.__name__)
def test_defaults_are_the_commands_defaults(function, command):
    # Every keyword default the signature shows is the one the command's --help prints.
    shown = help_defaults(command)
    compared = 0
    for name, p in inspect.signature(function).parameters.items():
        flag = "--" + name.rstrip("_").replace("_", "-")
        if p.default is None or isinstance(p.default, bool) or flag not in shown:
            continue
        text = shown[flag]
        if isinstance(p.default, tuple):
            assert tuple(float(x) for x in text.split(":")) == p.default, name
        elif isinstance(p.default, str):
            assert text == p.default, name
        else:
            assert float(text) == p.default, name
        compared += 1
    assert compared >= 2
    # A choice keyword: the command's choices, in its order (the default first), and its default.
    choices, switches = help_choices(command), help_switches(command)
    compared_choices = compared_switches = 0
    for name, p in inspect.signature(function).parameters.items():
        flag = "--" + name.rstrip("_").replace("_", "-")
        if name in oilc.CHOICES and flag in choices:
            listed, shown_default = choices[flag]
            assert listed == oilc.CHOICES[name], name
            if p.default is not None:
                assert p.default == listed[0] and shown_default == p.default, name
            compared_choices += 1
        # A boolean keyword: False is the command's switch --NAME, True its switch --no-NAME.
        if isinstance(p.default, bool):
            switch = flag if p.default is False else "--no-" + flag[2:]
            assert switch in switches, (name, switch)
            other = "--no-" + flag[2:] if p.default is False else flag
            assert other not in switches, (name, other)
            compared_switches += 1
    if command != "fit":  # the only function without a boolean keyword
        assert compared_switches >= 1, command  # force, norms, planar, simulation, ...
    if command != "robust":  # the only command without a choice option
        assert compared_choices >= 1, command
    # The choice lists are the commands': each value is taken, another refused.
    if command == "noise":
        for choice in oilc.CHOICES["route"]:
            run_cli("noise", "--waypoints", 12, "--route", choice, "--json")
        run_cli("noise", "--route", "bogus", expect=2)
        with pytest.raises(oilc.InputError, match="route"):
            oilc.noise(route="bogus")


def test_internal_imports_are_not_exported():
    names = dir(oilc)
    for name in ("json", "np", "os", "tempfile", "numpy"):
        assert name not in names
    namespace = {}
    exec("from oilc import *", namespace)
    assert {"tune", "robust", "noise", "frequency", "fit", "check", "region", "ResourceLimitError"} <= set(namespace)
    assert not {"json", "np", "os", "tempfile"} & set(namespace)


@pytest.mark.parametrize("call,name", [
    (lambda: oilc.eig(kl="1"), "kl"),
    (lambda: oilc.eig(planar="yes"), "planar"),
    (lambda: oilc.eig(mode=1), "mode"),
    (lambda: oilc.check(3), "gains"),
    (lambda: oilc.check(GAINS, margin="0.05"), "margin"),
    (lambda: oilc.robust(UNCERTAIN, grid="3"), "grid"),
    (lambda: oilc.tune(GAINS, kl_range=0.5), "kl_range"),
    (lambda: oilc.tune(GAINS, tune=1), "tune"),
    (lambda: oilc.noise(sigma=[1e-3]), "sigma"),
    (lambda: oilc.frequency(points="512"), "points"),
    (lambda: oilc.fit(42), "log"),
])
def test_a_wrong_type_is_a_type_error_naming_the_argument(call, name):
    with pytest.raises(TypeError, match=rf"^{name}: "):
        call()


@pytest.mark.parametrize("call,name,flags", [
    (lambda: oilc.check(GAINS, margin=2), "margin", ["check", "--gains", GAINS, "--margin", 2]),
    (lambda: oilc.check(GAINS, actuation_lag=-1), "actuation_lag", ["check", "--gains", GAINS, "--actuation-lag", -1]),
    (lambda: oilc.check(GAINS, max_power=0), "max_power", ["check", "--gains", GAINS, "--max-power", 0]),
    (lambda: oilc.check(GAINS, norms=False, max_power=10), "max_power",
     ["check", "--gains", GAINS, "--no-norms", "--max-power", 10]),
    (lambda: oilc.robust(UNCERTAIN, grid=1), "grid", ["robust", "--gains", UNCERTAIN, "--grid", 1]),
    (lambda: oilc.robust(GAINS), "gains", ["robust", "--gains", GAINS]),
    (lambda: oilc.tune(GAINS, kl_range=(0.5, 9)), "kl_range", ["tune", "--gains", GAINS, "--kl-range", "0.5:9"]),
    (lambda: oilc.tune(GAINS, tune="kf"), "tune", ["tune", "--gains", GAINS, "--tune", "kf"]),
    (lambda: oilc.tune(GAINS, points=5), "points", ["tune", "--gains", GAINS, "--points", 5]),
    (lambda: oilc.tune(GAINS, objective="pareto", points=1), "points",
     ["tune", "--gains", GAINS, "--objective", "pareto", "--points", 1]),
    (lambda: oilc.noise(sigma=2), "sigma", ["noise", "--sigma", 2]),
    (lambda: oilc.noise(force_lateral=5000), "force_lateral", ["noise", "--force-lateral", 5000]),
    (lambda: oilc.frequency(points=1), "points", ["frequency", "--points", 1]),
    (lambda: oilc.frequency(kf=1, kf_ds=0.5), "kf_ds", ["frequency", "--kf", 1, "--kf-ds", 0.5]),
    (lambda: oilc.fit(GAINS, stage="all"), "stage", ["fit", "--log", GAINS, "--stage", "all"]),
    (lambda: oilc.fit(GAINS, sigmas=20, uncertainty_out="u.yaml"), "sigmas", None),
])
def test_a_bad_value_is_an_input_error_naming_the_argument(call, name, flags):
    with pytest.raises(oilc.InputError) as e:
        call()
    assert e.value.parameter == name and str(e.value).startswith(name + ": ")
    assert "--" not in str(e.value).split(":", 1)[1] or name == "stage"
    if flags is not None:
        assert run_cli(*flags, expect=2).stdout == ""  # the command refuses it too


@pytest.mark.parametrize("command,function,base", [
    ("noise", oilc.noise, dict(waypoints=12)),
    ("tune", oilc.tune, dict(gains=GAINS, objective="pareto")),
    ("fit", oilc.fit, dict(log=GAINS, uncertainty_out="u.yaml")),
], ids=lambda x: x if isinstance(x, str) else "")
def test_a_range_the_help_states_is_the_one_both_front_ends_refuse(command, function, base, tmp_path):
    # Every option whose --help states a range "([lo, hi] unit)": a value past its upper end is
    # refused by the command and by the function with the same range and unit, naming it as typed.
    text = run_cli(command, "--help").stdout
    found = re.findall(r"^\s+(--[a-z0-9-]+)\s+(FLOAT|INT)=\S+\s+.*\(([\[(])(\S+), (\S+)\]( [^)]+)?\)$", text,
                       flags=re.M)
    model = inspect.signature(oilc.eig).parameters  # the model's and the plant's have their own tests
    ranges = [r for r in found if r[0][2:].replace("-", "_") in inspect.signature(function).parameters
              and r[0][2:].replace("-", "_") not in model]
    assert len(ranges) == {"noise": 7, "tune": 4, "fit": 1}[command], ranges
    base = dict(base)
    positional = base.pop("gains", None) or base.pop("log", None)
    flags = {"noise": ["--waypoints", 12], "tune": ["--gains", GAINS, "--objective", "pareto"],
             "fit": ["--log", GAINS, "--uncertainty-out", tmp_path / "u.yaml"]}[command]
    if command == "fit":
        base["uncertainty_out"] = tmp_path / "u.yaml"
    for flag, kind, bracket, lo, hi, unit in ranges:
        keyword = flag[2:].replace("-", "_")
        bad = int(float(hi)) + 1 if kind == "INT" else float(hi) * 2 + 1
        cli_flags, kw = list(flags), dict(base)
        if keyword == "max_evaluations":  # an option of tune's other objective
            cli_flags, kw = ["--gains", GAINS], {}
        p = run_cli(command, *cli_flags, flag, bad, expect=2)
        assert p.stderr.startswith(f"oilc: {flag}: must "), p.stderr
        assert f"{bracket}{lo}, {hi}]{unit}" in p.stderr, p.stderr
        args = [positional] if positional is not None else []
        with pytest.raises(oilc.InputError) as e:
            function(*args, **dict(kw, **{keyword: bad}))
        assert e.value.parameter == keyword and str(e.value).startswith(keyword + ": must ")
        assert f"{bracket}{lo}, {hi}]{unit}" in str(e.value), str(e.value)
    assert not any(tmp_path.iterdir())


def test_an_input_error_states_the_allowed_range():
    with pytest.raises(oilc.InputError, match=r"grid: .*\[2, 50\]"):
        oilc.robust(UNCERTAIN, grid=1)
    with pytest.raises(oilc.InputError, match=r"sigma: .*\[0, 1\]"):
        oilc.noise(sigma=2)


def test_a_refusal_for_cost_is_a_resource_error_naming_the_argument(monkeypatch):
    # The limits the commands' --force overrides (docs/configuration.md, "Long work"), made tiny.
    monkeypatch.setenv("OILC_LIMIT_SECONDS", "1e-9")
    cases = [(lambda **f: oilc.region(waypoints=24, kf="0.5,1", kl="0.5,1", **f), "kl"),
             (lambda **f: oilc.robust(LAGGED, grid=2, refine_starts=0, **f), "grid"),
             (lambda **f: oilc.noise(waypoints=24, **f), "waypoints"),
             (lambda **f: oilc.tune(LAGGED, max_evaluations=10, **f), "max_evaluations"),
             (lambda **f: oilc.tune(LAGGED, max_evaluations=10, t_iter=[1.8, 2.4], **f), "t_iter"),
             (lambda **f: oilc.tune(LAGGED, objective="pareto", points=2, **f), "points")]
    for call, name in cases:
        with pytest.raises(oilc.ResourceLimitError) as e:
            call()
        assert isinstance(e.value, RuntimeError) and not isinstance(e.value, ValueError)
        assert e.value.parameter == name and str(e.value).startswith(name + ": ")
        assert "force=True runs it anyway" in str(e.value) and "--force" not in str(e.value)
        call(force=True)  # force=True runs it
    # The command refuses the same work with exit status 2 and runs it with --force.
    p = run_cli("region", "--waypoints", 24, "--kf", "0.5,1", "--kl", "0.5,1", "--quiet", expect=2)
    assert "--kl" in p.stderr


def test_an_empty_output_file_name_is_refused_not_taken_for_none(tmp_path):
    # As the commands refuse --output '' and --uncertainty-out '': None is "no file", '' a mistake.
    cases = [(lambda: oilc.tune(LAGGED, objective="pareto", points=2, output=""), "output"),
             (lambda: oilc.fit(str(tmp_path / "missing.csv"), uncertainty_out=""), "uncertainty_out")]
    for call, name in cases:
        with pytest.raises(oilc.InputError) as e:
            call()
        assert e.value.parameter == name, str(e.value)
    assert list(tmp_path.iterdir()) == []


def test_check_refusal_names_the_key_that_sets_the_size(monkeypatch):
    monkeypatch.setenv("OILC_LIMIT_SECONDS", "1e-9")
    with pytest.raises(oilc.ResourceLimitError) as e:
        oilc.check(GAINS, norms=False)
    assert e.value.parameter == "walking.dt_ilc"
    assert oilc.check(GAINS, norms=False, force=True).spectral_radius < 1


# ---- check ---------------------------------------------------------------------------------

def test_check_with_plant_keywords_is_the_commands_json_and_numpys_radius():
    r = oilc.check(GAINS, margin=0.05, actuation_lag=0.015, norms=False)
    j = cli_json("check", "--gains", GAINS, "--margin", 0.05, "--actuation-lag", 0.015, "--no-norms")
    assert r["pass"] == j["pass"] and r.spectral_radius == j["spectral_radius"] and r.axes == j["axes"]
    assert r.model == j["model"] and r.deciding_axis == j["deciding_axis"] and r.norm2 is None
    # The lag took effect, and numpy's radius of the lagged matrix is the check's.
    assert r.model != oilc.check(GAINS, norms=False).model
    rho = numpy_rho(**file_model(r.model, actuation_lag=0.015))
    assert r.spectral_radius == pytest.approx(rho, rel=1e-9)
    assert r["pass"] == (rho <= 0.95)
    # The per-axis radii: each axis alone (the plane matrix with the other axis's gain alike).
    for axis in r.axes:
        kl = axis["kl"]
        alone = numpy_rho(**dict(file_model(r.model, actuation_lag=0.015), kl=kl, kl_sagittal=kl))
        assert axis["spectral_radius"] == pytest.approx(alone, rel=1e-9)


# ---- robust --------------------------------------------------------------------------------

ROBUST = dict(grid=3, refine_starts=1, refine_evaluations=10, quick_grid=2)
ROBUST_FLAGS = ["--grid", 3, "--refine-starts", 1, "--refine-evaluations", 10, "--quick-grid", 2]


@pytest.fixture(scope="module")
def robust_result():
    return oilc.robust(LAGGED, **ROBUST)


def test_robust_is_the_commands_json(robust_result):
    j = cli_json("robust", "--gains", LAGGED, *ROBUST_FLAGS, "--quiet")
    r = robust_result
    for key in ("worst_spectral_radius", "worst_point", "nominal_spectral_radius", "axes", "deciding_axis",
                "margin_scale", "uncertainty", "model", "sensitivities"):
        assert r[key] == j[key], key


def test_robust_worst_case_is_numpys_radius_there_and_bounds_the_grid(robust_result):
    r = robust_result
    nominal = numpy_rho(**file_model(r.model))
    assert r.nominal_spectral_radius == pytest.approx(nominal, rel=1e-9)
    w = r.worst_point
    worst = numpy_rho(**file_model(r.model, mass_error=w["mass_error"], height_error=w["height_error"],
                                   actuation_lag=w["actuation_lag"]))
    assert r.worst_spectral_radius == pytest.approx(worst, rel=1e-7)
    # The search's worst case is at least numpy's radius at every vertex and the centre of the box.
    box = r.uncertainty
    corners = [(m, h, a) for m in box["mass_error"] for h in box["height_error"] for a in box["actuation_lag"]]
    corners.append(tuple(np.mean(box[k]) for k in ("mass_error", "height_error", "actuation_lag")))
    for m, h, a in corners:
        rho = numpy_rho(**file_model(r.model, mass_error=m, height_error=h, actuation_lag=a))
        assert rho <= r.worst_spectral_radius + 1e-9, (m, h, a)
    assert r.worst_spectral_radius >= r.nominal_spectral_radius


# ---- tune ----------------------------------------------------------------------------------

def test_tune_is_the_commands_json_and_numpys_minimum():
    r = oilc.tune(GAINS, axis="lateral", max_evaluations=40)
    j = cli_json("tune", "--gains", GAINS, "--axis", "lateral", "--max-evaluations", 40, "--quiet")
    for key in ("kl", "worst_spectral_radius", "gains_file", "axes", "deciding_axis", "converges", "model"):
        assert r[key] == j[key], key
    np.testing.assert_array_equal(r.spectral_radius_per_t_iter, j["spectral_radius_per_t_iter"])
    assert list(r.gains_file) == ["learning.kl_lateral"]
    # numpy's radius of the lateral axis at the tuned gain is the objective ...
    model = file_model(r.model)
    lateral = dict(model, kl_sagittal=None, kl=r.kl, planar=False)
    lateral.pop("kl_sagittal")
    assert r.worst_spectral_radius == pytest.approx(numpy_rho(**lateral), rel=1e-7)
    # ... and no lower than scipy's bounded minimum of numpy's radius over the range, to 1e-3.
    from scipy.optimize import minimize_scalar
    lo, hi = inspect.signature(oilc.tune).parameters["kl_range"].default
    best = minimize_scalar(lambda kl: numpy_rho(**dict(lateral, kl=kl)), bounds=(lo, hi), method="bounded",
                           options={"xatol": 1e-4})
    assert r.worst_spectral_radius <= best.fun + 1e-3


def test_tune_over_several_timings_is_the_commands_json():
    r = oilc.tune(GAINS, t_iter=[1.8, 2.4], max_evaluations=20)  # a file without a box
    j = cli_json("tune", "--gains", GAINS, "--t-iter", "1.8,2.4", "--max-evaluations", 20, "--quiet")
    assert r.kl == j["kl"] and r.t_iter == [1.8, 2.4] == j["t_iter"]
    np.testing.assert_array_equal(r.spectral_radius_per_t_iter, j["spectral_radius_per_t_iter"])
    # The objective is the worst timing: numpy's radius of the tuned gain (both axes) at each one.
    model = file_model(r.model)
    for t_iter, rho in zip(r.t_iter, r.spectral_radius_per_t_iter):
        n = round(t_iter / 0.01)  # walking.dt_ilc of the file
        assert rho == pytest.approx(numpy_rho(**dict(model, waypoints=n, t_iter=t_iter, kl=r.kl, kl_sagittal=r.kl)),
                                    rel=1e-7)
    assert r.worst_spectral_radius == max(r.spectral_radius_per_t_iter)


@pytest.fixture(scope="module")
def pareto_result():
    return oilc.tune(GAINS, objective="pareto", points=7)


def test_pareto_is_the_commands_json(pareto_result, tmp_path):
    j = cli_json("tune", "--gains", GAINS, "--objective", "pareto", "--points", 7, "--quiet",
                 "--output", tmp_path / "p.csv")
    r = pareto_result
    assert r.front == j["front"] and r.evaluated == j["evaluated"] and r.model == j["model"]
    # The data are the command's CSV.
    csv = np.genfromtxt(tmp_path / "p.csv", delimiter=",", names=True)
    for column in csv.dtype.names:
        np.testing.assert_array_equal(np.asarray(r.data[column], dtype=float), csv[column], err_msg=column)


def test_pareto_front_is_non_dominated_and_numpys_radii(pareto_result):
    d = pareto_result.data
    rho, rms, front = d["worst_spectral_radius"], d["stochastic_rms"], d["on_front"]
    assert front.any() and d["kl"].size == 7
    for i in np.flatnonzero(front):
        dominated = (rho <= rho[i]) & (rms <= rms[i]) & ((rho < rho[i]) | (rms < rms[i]))
        assert not dominated.any()
    for i in np.flatnonzero(d["converges"] & ~front):  # every other converging gain is dominated
        assert (((rho <= rho[i]) & (rms <= rms[i]) & ((rho < rho[i]) | (rms < rms[i]))) & front).any()
    model = file_model(pareto_result.model)
    for i in np.flatnonzero(front):
        kl = d["kl"][i]
        assert rho[i] == pytest.approx(numpy_rho(**dict(model, kl=kl, kl_sagittal=kl)), rel=1e-7)


# ---- noise ---------------------------------------------------------------------------------

def test_noise_is_the_commands_json_and_the_closed_form_limit():
    kw = dict(waypoints=24, t_iter=2.4, kf=0.8, kl=0.6, sigma=2e-3)
    r = oilc.noise(**kw)
    j = cli_json("noise", "--waypoints", 24, "--t-iter", 2.4, "--kf", 0.8, "--kl", 0.6, "--sigma", 2e-3)
    for key in ("stochastic_rms", "rms_offset", "spectral_radius", "repetitive_residual", "model"):
        assert r[key] == j[key], key
    assert r.per_waypoint == j["per_waypoint"]
    for key in j["per_waypoint"][0]:
        np.testing.assert_array_equal(r.data[key], [w[key] for w in j["per_waypoint"]], err_msg=key)
    assert np.sqrt(np.mean(r.data["rms_measured_error"] ** 2)) == pytest.approx(r.stochastic_rms, rel=1e-12)
    assert r.spectral_radius == pytest.approx(numpy_rho(waypoints=24, t_iter=2.4, kf=0.8, kl=0.6), rel=1e-9)
    # At T_iter >> b every waypoint is the AR(1) process u' = (k_f - k_l) u - k_l eta:
    # Var u = k_l^2 sigma^2 / (1 - (k_f - k_l)^2) (docs/noise.md).
    long = oilc.noise(waypoints=24, t_iter=12.0, kf=0.8, kl=0.6, sigma=2e-3)
    assert long.rms_offset == pytest.approx(0.6 * 2e-3 / np.sqrt(1 - 0.2 ** 2), rel=1e-3)
    # The statistics scale with sigma (a linear loop).
    assert oilc.noise(**dict(kw, sigma=4e-3)).stochastic_rms == pytest.approx(2 * r.stochastic_rms, rel=1e-9)


# ---- frequency -----------------------------------------------------------------------------

def test_frequency_is_the_commands_json_and_its_own_samples(tmp_path):
    r = oilc.frequency(waypoints=240, kf=0.8, kl=1.0, points=65)
    j = cli_json("frequency", "--waypoints", 240, "--kf", 0.8, "--kl", 1, "--points", 65,
                 "--output", tmp_path / "h.csv")
    assert_same_as_json(r, j)
    csv = np.genfromtxt(tmp_path / "h.csv", delimiter=",", names=True)
    for column in ("theta", "frequency_hz", "magnitude", "phase"):
        np.testing.assert_array_equal(r.data[column], csv[column], err_msg=column)
    H = r.data["H"]
    np.testing.assert_allclose(np.abs(H), r.data["magnitude"], rtol=1e-12)
    np.testing.assert_allclose(np.angle(H), r.data["phase"], atol=1e-12)
    np.testing.assert_allclose(r.data["theta"], np.linspace(0, np.pi, 65), atol=1e-15)
    dt = 2.4 / 240
    np.testing.assert_allclose(r.data["frequency_hz"], r.data["theta"] / (2 * np.pi * dt), rtol=1e-12)
    # H = Q / P on the circle, and the roots lambda of lambda^n P - Q (numpy's, on the reported
    # coefficients) are the step-map eigenvalues: lambda^n are those of the iteration matrix.
    P, Q = np.array(r.P), np.array(r.Q)
    z = np.exp(1j * r.data["theta"])
    np.testing.assert_allclose(H, np.polyval(Q[::-1], z) / np.polyval(P[::-1], z), rtol=1e-9, atol=1e-12)
    f = np.zeros(240 + P.size, dtype=float)  # ascending powers
    f[240:240 + P.size] += P
    f[:Q.size] -= Q
    roots = np.roots(f[::-1])
    assert np.max(np.abs(roots)) ** 240 == pytest.approx(numpy_rho(waypoints=240, kf=0.8, kl=1.0), rel=1e-6)
    # The certificate (H stable, max |H| < 1) implies numpy's radius < 1 (Rouche); here it holds.
    assert r.certified and np.max(r.data["magnitude"]) < 1
    assert numpy_rho(waypoints=240, kf=0.8, kl=1.0) < 1
    # k_f = k_l: H = (k_f - k_l)(...) vanishes on the whole circle.
    assert np.max(oilc.frequency(waypoints=240, kf=1.0, kl=1.0, points=9).data["magnitude"]) == 0


# ---- fit -----------------------------------------------------------------------------------

def test_fit_is_the_commands_json_and_recovers_the_simulated_plant(tmp_path):
    log = tmp_path / "log.csv"
    run_cli("simulate", "--set", "walking.iterations=3", "--set", "disturbance.force_lateral=30",
            "--set", "model.actuation_lag=0.02", "--trajectory-csv", log, "--decimation", 10)
    r = oilc.fit(log, uncertainty_out=tmp_path / "u.yaml")
    j = cli_json("fit", "--log", log)
    assert_same_as_json(r, j)
    # The truth of the simulation: the model's b (simulate's default) and the 20 ms lag.
    b = inspect.signature(oilc.fit).parameters["b"].default
    assert r.b == pytest.approx(b, rel=0.02)
    assert r.actuation_lag == pytest.approx(0.02, rel=0.2)
    # The uncertainty block it wrote makes a gains file that oilc.check reads.
    assert "uncertainty:" in (tmp_path / "u.yaml").read_text()


# ---- region --------------------------------------------------------------------------------

def test_region_is_the_commands_json_and_numpys_radii():
    r = oilc.region(waypoints=24, t_iter=1.2, kf="0.5,1,1.5", kl="0:2:0.5")
    j = cli_json("region", "--waypoints", 24, "--t-iter", 1.2, "--kf", "0.5,1,1.5", "--kl", "0:2:0.5", "--quiet")
    for key in ("false_stable_cells", "false_unstable_cells", "model"):
        assert r[key] == j[key], key
    assert r.spectral_radius.shape == (3, 5)
    for i, kf in enumerate(r.kf_values):
        for k, kl in enumerate(r.kl_values):
            assert r.spectral_radius[i, k] == pytest.approx(numpy_rho(waypoints=24, t_iter=1.2, kf=kf, kl=kl),
                                                            rel=1e-7, abs=1e-12)


# ---- the docstrings name real fields ---------------------------------------------------------

def test_the_fields_a_docstring_names_are_the_results(tmp_path):
    log = tmp_path / "log.csv"
    run_cli("simulate", "--set", "walking.iterations=3", "--set", "model.actuation_lag=0.02",
            "--trajectory-csv", log, "--decimation", 10)
    calls = {"check": lambda: oilc.check(LAGGED, norms=False), "robust": lambda: oilc.robust(LAGGED, grid=2),
             "noise": lambda: oilc.noise(waypoints=24), "frequency": lambda: oilc.frequency(waypoints=24, points=5),
             "fit": lambda: oilc.fit(log), "region": lambda: oilc.region(waypoints=24, kf="0.5,1", kl="0.5,1")}
    for name, call in calls.items():
        result = call()
        doc = getattr(oilc, name).__doc__.split("\n\n")[0]  # the paragraph of the fields
        named = set(re.findall(r"``(\w+)``", doc))
        assert named and not {n for n in named if n not in result} - {"gains"}, name
