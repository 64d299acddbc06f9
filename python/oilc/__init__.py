"""oilc: analysis of VRP-OILC, the online iterative learning control of the Virtual Repellent
Point for DCM-based biped walking, from Python (docs/python.md).

Every function does what the `oilc` command of the same name does, by the same library calls,
with the command's options as keyword arguments ('-' written '_', e.g. ``t_iter`` for
``--t-iter``, ``from_`` for ``--from``), and returns a :class:`Result` whose fields are the names
of the command's JSON output; eigenvalues, branches, maps and trajectories are numpy arrays.

The keyword arguments have the command's defaults, the library's own constants (read from the
compiled module), and ``inspect.signature`` shows them; the allowed values of a choice keyword
are in :data:`CHOICES`. An argument of the wrong type (text for a number, a number for a choice)
is a ``TypeError``, and so is an unknown keyword. A bad value raises :class:`InputError` (a
``ValueError``) naming the argument in ``.parameter`` and its allowed range, as the command
exits with status 2. Work whose cost estimate exceeds the limits that the command's ``--force``
overrides raises :class:`ResourceLimitError` (a ``RuntimeError``) naming the argument that sets
the cost in ``.parameter``; ``force=True`` runs it anyway. A result that cannot be computed
trustworthily raises :class:`NumericalError` (a ``RuntimeError``).
"""

import json as _json
import os as _os
import tempfile as _tempfile

import numpy as _np

from . import _oilc
from ._oilc import InputError, NumericalError, ResourceLimitError, __version__

__all__ = [
    "Result", "InputError", "NumericalError", "ResourceLimitError", "CHOICES", "eig", "iteration_matrix",
    "boundary", "sweep", "region", "locus", "fixed_point", "simulate", "check", "robust", "tune", "noise",
    "frequency", "fit", "__version__",
]

_D = _oilc.defaults()  # the library's defaults (ModelSettings, RobustOptions, TuningSpec, ...)
_M, _S = _D["model"], _D["spectrum"]

#: The allowed values of each choice keyword (mode, terminal, measurement, method, tune, axis,
#: objective, convergence, route, stage), the default first: the lists the commands check.
CHOICES = {name: tuple(values) for name, values in _D["choices"].items()}


def _given(arguments, *drop):
    """A call's keyword arguments as the compiled functions take them (None: not given)."""
    return {k: v for k, v in arguments.items() if k not in drop}


def _path(p):
    """A path-like argument as text (anything else is passed on for the type check)."""
    return _os.fspath(p) if isinstance(p, _os.PathLike) else p


class Result:
    """Named fields of one result (the command's JSON keys). ``r.spectral_radius`` and
    ``r["spectral_radius"]`` are the same; ``r.to_dict()`` gives every field; a key that is a
    Python keyword (``pass`` of :func:`check`) is read as ``r["pass"]``."""

    def __init__(self, kind, fields):
        object.__setattr__(self, "_kind", kind)
        object.__setattr__(self, "_fields", dict(fields))

    def __getattr__(self, name):
        try:
            return self._fields[name]
        except KeyError:
            raise AttributeError(f"{self._kind} has no field '{name}' (fields: {', '.join(self._fields)})") from None

    def __setattr__(self, name, value):
        raise AttributeError(f"{self._kind} is read-only")

    def __getitem__(self, key):
        return self._fields[key]

    def __contains__(self, key):
        return key in self._fields

    def __dir__(self):
        return list(self._fields) + ["keys", "to_dict"]

    def keys(self):
        return self._fields.keys()

    def to_dict(self):
        return dict(self._fields)

    def __repr__(self):
        def short(v):
            if isinstance(v, _np.ndarray):
                return f"array(shape={v.shape}, dtype={v.dtype})"
            if isinstance(v, (dict, list)) and len(repr(v)) > 60:
                return f"{type(v).__name__}(len={len(v)})"
            return repr(v)
        body = ", ".join(f"{k}={short(v)}" for k, v in self._fields.items())
        return f"{self._kind}({body})"


def eig(*, waypoints=_M["waypoints"], t_iter=_M["t_iter"], kf=_M["kf"], kl=_M["kl"], b=_M["b"], kxi=_M["kxi"],
        mode=_M["mode"], terminal=_M["terminal"], kf_ds=None, kl_sagittal=None, turn_angle=_M["turn_angle"],
        ds_share=_M["ds_share"], planar=_M["planar"], q_filter=_M["q_filter"], mass_error=_M["mass_error"],
        height_error=_M["height_error"], actuation_lag=_M["actuation_lag"], delay_samples=_M["delay_samples"],
        measurement=_M["measurement"], lowpass_cutoff=_M["lowpass_cutoff"], sample_time=_M["sample_time"],
        method=_S["method"], norms=_S["norms"], max_power=_S["max_power"], force=False):
    """Spectrum of the iteration matrix (``oilc eig --json``): ``spectral_radius``,
    ``eigenvalues`` (complex array, decreasing modulus), ``norm2``, ``transient_peak``, ...

    The model keywords (those of every model function): waypoints, t_iter [s], kf, kl, b [s],
    kxi [1/s], mode (CHOICES["mode"]), terminal, kf_ds and kl_sagittal (None: as kf and kl),
    turn_angle [deg], ds_share, planar, q_filter [waypoints], and the plant's mass_error,
    height_error [m], actuation_lag [s], delay_samples, measurement, lowpass_cutoff [Hz],
    sample_time [s] (0: continuous time).
    method (CHOICES["method"]); norms: ||A||_2 and the transient peak (max_power powers searched
    for it); force=True runs a spectrum refused for its cost estimate (ResourceLimitError naming
    waypoints)."""
    return Result("EigResult", _oilc.eig(**_given(locals())))


def iteration_matrix(*, waypoints=_M["waypoints"], t_iter=_M["t_iter"], kf=_M["kf"], kl=_M["kl"], b=_M["b"],
        kxi=_M["kxi"], mode=_M["mode"], terminal=_M["terminal"], kf_ds=None, kl_sagittal=None,
        turn_angle=_M["turn_angle"], ds_share=_M["ds_share"], planar=_M["planar"], q_filter=_M["q_filter"],
        mass_error=_M["mass_error"], height_error=_M["height_error"], actuation_lag=_M["actuation_lag"],
        delay_samples=_M["delay_samples"], measurement=_M["measurement"], lowpass_cutoff=_M["lowpass_cutoff"],
        sample_time=_M["sample_time"]):
    """The lifted iteration matrix A as a 2-D numpy array (the model keywords of :func:`eig`)."""
    return _oilc.iteration_matrix(**_given(locals()))


def boundary(*, kf=None, kl=None, range=_D["boundary"]["range"], tolerance=_D["boundary"]["tolerance"],
        critical_t_iter=False, t_range=_D["boundary"]["t_range"], waypoints=_M["waypoints"],
        t_iter=_M["t_iter"], b=_M["b"], kxi=_M["kxi"], mode=_M["mode"], terminal=_M["terminal"], kf_ds=None,
        kl_sagittal=None, turn_angle=_M["turn_angle"], ds_share=_M["ds_share"], planar=_M["planar"],
        q_filter=_M["q_filter"], mass_error=_M["mass_error"], height_error=_M["height_error"],
        actuation_lag=_M["actuation_lag"], delay_samples=_M["delay_samples"], measurement=_M["measurement"],
        lowpass_cutoff=_M["lowpass_cutoff"], sample_time=_M["sample_time"]):
    """Stable gain intervals (``oilc boundary --json``): give kf (k_l free) or kl (k_f free);
    ``intervals`` is a list of (lo, hi), ``crossings`` an array, ``rule_interval`` the rule's.
    range: (FROM, TO) of the free gain; tolerance: the accuracy of the ends. With
    critical_t_iter=True and both gains: ``critical_t_iter`` and the T_iter ``crossings`` [s] in
    t_range [s]. The model keywords of :func:`eig` (kf_ds and kl_sagittal, when given, keep
    their values)."""
    return Result("BoundaryResult", _oilc.boundary(**_given(locals())))


def _read_sweep(csv_path):
    with open(csv_path + ".json", encoding="utf-8") as f:
        sidecar = _json.load(f)
    with open(csv_path, encoding="utf-8") as f:
        header = f.readline().strip().split(",")
    data = _np.loadtxt(csv_path, delimiter=",", skiprows=1, ndmin=2)
    columns = {name: data[:, i] for i, name in enumerate(header)}
    for name in ("config", "waypoints", "eig", "transient_peak_power"):
        if name in columns:
            columns[name] = columns[name].astype(_np.int64)
    fields = dict(sidecar)
    fields["axes"] = {name: _np.asarray(a["values"], dtype=float) for name, a in sidecar["swept"].items()}
    fields["data"] = columns
    return fields


def sweep(output=None, *, waypoints=_D["sweep"]["waypoints"], t_iter=_D["sweep"]["t_iter"], t=None,
        kf=_D["sweep"]["kf"], kl=_D["sweep"]["kl"], b=_D["sweep"]["b"], kxi=_D["sweep"]["kxi"],
        eigenvalues=_D["sweep"]["eigenvalues"], norms=_D["sweep"]["norms"], method=_S["method"],
        threads=_D["sweep"]["threads"], kf_ds=None, kl_sagittal=None, turn_angle=_M["turn_angle"],
        ds_share=_M["ds_share"], planar=_M["planar"], q_filter=_M["q_filter"], mass_error=_M["mass_error"],
        height_error=_M["height_error"], actuation_lag=_M["actuation_lag"], delay_samples=_M["delay_samples"],
        measurement=_M["measurement"], lowpass_cutoff=_M["lowpass_cutoff"], sample_time=_M["sample_time"]):
    """A sweep over a grid (``oilc sweep``): each of waypoints, t_iter (or t, the waypoint
    duration [s], instead), kf, kl, b [s], kxi [1/s] is a number, a list or the CLI's
    'FROM:TO:STEP'. ``data`` maps each CSV column to an array, ``axes`` each swept parameter to
    its values; the other fields are the JSON sidecar's. With ``output`` the CSV and its sidecar
    are also kept there (byte for byte the command's). eigenvalues: one row per eigenvalue;
    norms: ||A||_2 and the transient peak; threads (0: all cores); the other model keywords of
    :func:`eig`."""
    options = _given(locals(), "output")
    if t is not None and t_iter is _D["sweep"]["t_iter"]:
        del options["t_iter"]  # t given, t_iter left at its default: t is swept
    if output is not None:
        path = _os.fspath(output)
        _oilc.sweep_to(path, **options)
        return Result("SweepResult", _read_sweep(path))
    with _tempfile.TemporaryDirectory(prefix="oilc-sweep-") as d:
        path = _os.path.join(d, "sweep.csv")
        _oilc.sweep_to(path, **options)
        return Result("SweepResult", _read_sweep(path))


def region(*, kf=_D["region"]["kf"], kl=_D["region"]["kl"], robust=None, threads=_D["region"]["threads"],
        waypoints=_M["waypoints"], t_iter=_M["t_iter"], b=_M["b"], kxi=_M["kxi"], mode=_M["mode"],
        terminal=_M["terminal"], kf_ds=None, kl_sagittal=None, turn_angle=_M["turn_angle"],
        ds_share=_M["ds_share"], planar=_M["planar"], q_filter=_M["q_filter"], mass_error=_M["mass_error"],
        height_error=_M["height_error"], actuation_lag=_M["actuation_lag"], delay_samples=_M["delay_samples"],
        measurement=_M["measurement"], lowpass_cutoff=_M["lowpass_cutoff"], sample_time=_M["sample_time"],
        force=False):
    """The (k_f, k_l) map against the rule |k_f - k_l| < 1 (``oilc region --json``):
    ``spectral_radius[i, j]`` at (``kf_values[i]``, ``kl_values[j]``), ``marginal`` likewise,
    and the command's counts and areas. kf and kl: a number, a list or the command's
    'FROM:TO:STEP'; robust: a gains dict or file with an uncertainty block (each cell is then the
    worst case over its box); threads (0: all cores); the model keywords of :func:`eig` except
    kf and kl; force=True runs a map refused for its cost estimate (ResourceLimitError naming
    kl)."""
    return Result("RegionResult", _oilc.region(**_given(dict(locals(), robust=_path(robust)))))


def locus(*, over=_D["locus"]["over"], from_=_D["locus"]["from_"], to=_D["locus"]["to"],
        steps=_D["locus"]["steps"], method=_S["method"], waypoints=_M["waypoints"], t_iter=_M["t_iter"],
        kf=_M["kf"], kl=_M["kl"], b=_M["b"], kxi=_M["kxi"], mode=_M["mode"], terminal=_M["terminal"],
        kf_ds=None, kl_sagittal=None, turn_angle=_M["turn_angle"], ds_share=_M["ds_share"], planar=_M["planar"],
        q_filter=_M["q_filter"], mass_error=_M["mass_error"], height_error=_M["height_error"],
        actuation_lag=_M["actuation_lag"], delay_samples=_M["delay_samples"], measurement=_M["measurement"],
        lowpass_cutoff=_M["lowpass_cutoff"], sample_time=_M["sample_time"]):
    """Eigenvalue branches over kl, kf or t_iter (``oilc locus``): ``parameters`` (steps),
    ``branches`` (complex, branch x step), ``max_branch`` (the branch of largest modulus per
    step), ``max_eigenvalue``, ``crossings`` of the unit circle. over (CHOICES["over"]): the
    parameter from ``from_`` to ``to`` in ``steps`` values, ends included; method
    (CHOICES["method"]); the model keywords of :func:`eig`."""
    r = _oilc.locus(**_given(locals()))
    steps = _np.arange(r["parameters"].size)
    r["max_eigenvalue"] = r["branches"][r["max_branch"], steps] if steps.size else _np.array([], complex)
    return Result("LocusResult", r)


def fixed_point(*, force_lateral=_D["fixed_point"]["force_lateral"], mass=_D["fixed_point"]["mass"],
        sim_dt=_D["fixed_point"]["sim_dt"], simulation=True, waypoints=_D["fixed_point"]["waypoints"],
        t_iter=_M["t_iter"], kf=_M["kf"], kl=_M["kl"], b=_M["b"], kxi=_M["kxi"], mode=_M["mode"],
        terminal=_M["terminal"], kf_ds=None, kl_sagittal=None, turn_angle=_M["turn_angle"],
        ds_share=_M["ds_share"], planar=_M["planar"], q_filter=_M["q_filter"], mass_error=_M["mass_error"],
        height_error=_M["height_error"], actuation_lag=_M["actuation_lag"], delay_samples=_M["delay_samples"],
        measurement=_M["measurement"], lowpass_cutoff=_M["lowpass_cutoff"], sample_time=_M["sample_time"]):
    """Converged VRP offsets under a constant lateral force by every route
    (``oilc fixed-point --json``): ``closed_form``, ``lifted``, ``sparse``, ``simulated``
    (each with v_m, v_c [m]), ``converges``. force_lateral [N], mass [kg], sim_dt: the largest
    simulation step [s], simulation: run the standing walk too; the model keywords of
    :func:`eig` (waypoints defaults to the closed form's one)."""
    return Result("FixedPointResult", _oilc.fixed_point(**_given(locals())))


def simulate(config=None, trajectory=True, decimation=1):
    """Closed-loop point-mass walking with the learner (``oilc simulate --json``). ``config``:
    a dict of configuration keys, nested ({'disturbance': {'force_lateral': 30}}) or dotted
    ({'disturbance.force_lateral': 30}), or the path of a YAML file. ``iterations`` as in the
    JSON, ``errors`` the same per iteration as arrays, ``trajectory`` t [s] and (samples x 3)
    arrays v_d, v_l, v_c, v_m, xi_d, xi_l, xi, x [m]."""
    return Result("SimulationResult", _oilc.simulate(config, trajectory=trajectory, decimation=decimation))


def check(gains, *, margin=_D["check"]["margin"], norms=_D["check"]["norms"],
        max_power=_D["check"]["max_power"], mass_error=None, height_error=None, actuation_lag=None,
        delay_samples=None, measurement=None, lowpass_cutoff=None, sample_time=None, force=False):
    """The gain check of ``oilc check --json``: ``gains`` is a dict of gains-file keys (nested
    or dotted, e.g. {'learning': {'kf_ss': 0.8}}) or a gains file's path. ``r["pass"]`` (also
    ``r.passed``), ``spectral_radius``, ``marginal``, ``axes`` (rho per axis),
    ``deciding_axis``, ``worst_spectral_radius`` with an uncertainty box.

    margin: pass only if rho <= 1 - margin (the worst case with a box); norms: ||A||_2 and the
    transient peak of the nominal spectrum (the verdict does not use them), max_power powers
    searched for the peak. The plant keywords mass_error, height_error [m], actuation_lag [s], delay_samples,
    measurement, lowpass_cutoff [Hz], sample_time [s] override the gains file's keys (None: the
    file's value). force=True runs a check refused for its cost estimate
    (ResourceLimitError naming walking.dt_ilc, or max_power)."""
    r = _oilc.check(_path(gains), **_given(locals(), "gains"))
    r["passed"] = r["pass"]
    return Result("CheckResult", r)


def robust(gains, *, grid=_D["robust"]["grid"], delay_points=_D["robust"]["delay_points"],
        refine_starts=_D["robust"]["refine_starts"], refine_evaluations=_D["robust"]["refine_evaluations"],
        scale_cap=_D["robust"]["scale_cap"], scale_tolerance=_D["robust"]["scale_tolerance"],
        quick_grid=_D["robust"]["quick_grid"], threads=_D["robust"]["threads"], force=False):
    """Robust convergence over the gains file's uncertainty box (``oilc robust --json``):
    ``nominal_spectral_radius``, the worst case over the box (``worst_spectral_radius``, the
    plant ``worst_point`` where it is attained, ``axes`` per axis, ``deciding_axis``),
    ``margin_scale`` (the largest stable scale of the box),
    ``sensitivities`` (d rho / d error, units in ``sensitivity_units``), ``search`` (its grid and
    evaluations).

    gains: a dict or path with an ``uncertainty`` block. grid: points per error range, ends
    included; delay_points, quick_grid: of the quick search; refine_starts, refine_evaluations:
    the BOBYQA refinement; scale_cap, scale_tolerance: the margin scale's search; threads (0: all
    cores); force=True runs a search refused for its cost estimate (ResourceLimitError naming
    grid)."""
    return Result("RobustResult", _oilc.robust(_path(gains), **_given(locals(), "gains")))


def tune(gains, *, t_iter=None, tune=_D["tune"]["tune"], axis=_D["tune"]["axis"],
        kl_range=_D["tune"]["kl_range"], kf_ds_range=_D["tune"]["kf_ds_range"],
        max_evaluations=_D["tune"]["max_evaluations"], objective=_D["tune"]["objective"],
        convergence=_D["tune"]["convergence"], noise_sigma=_D["tune"]["noise_sigma"],
        points=_D["tune"]["points"], refine=_D["tune"]["refine"], output=None, mass_error=None,
        height_error=None, actuation_lag=None, delay_samples=None, measurement=None, lowpass_cutoff=None,
        sample_time=None, force=False):
    """Gain selection (``oilc tune --json``) for the gains file ``gains`` (a dict or a path).

    objective='rho': the gains of the smallest worst-case spectral radius (NLopt, at most
    max_evaluations evaluations): ``kl``, ``kf_ds``, ``worst_spectral_radius``,
    ``spectral_radius_per_t_iter`` (array, one per t_iter), ``axes``, ``deciding_axis``,
    ``converges``, ``gains_file`` (the lines to paste). objective='pareto': the front of
    convergence (CHOICES["convergence"]) against the stochastic RMS of v_m - v_d under a noise of
    std noise_sigma [m], over a grid of ``points`` values per tuned gain and ``refine`` rounds:
    the command's ``front``, and ``data``, every gain evaluated as the columns of the command's
    --output CSV (arrays kl, kf_ds, converges, worst_spectral_radius, iterations_to_10x,
    stochastic_rms [m], on_front, round; NaN where absent); ``output`` also writes that CSV and
    its sidecar.

    t_iter: the iteration durations to cover [s] (None: the file's); tune (CHOICES["tune"]):
    which gains move; axis (CHOICES["axis"], objective 'rho'): whose k_l; kl_range, kf_ds_range:
    (FROM, TO) of the search. A keyword of the other objective given other than its default is
    refused. The plant keywords mass_error, height_error [m], actuation_lag [s], delay_samples,
    measurement, lowpass_cutoff [Hz], sample_time [s] override the gains file's keys (None: the
    file's value). force=True runs a search refused for its cost estimate
    (ResourceLimitError naming max_evaluations with one timing, t_iter with several, or points)."""
    r = _oilc.tune(_path(gains), **_given(dict(locals(), output=_path(output)), "gains"))
    return Result("ParetoResult" if objective == "pareto" else "TuneResult", r)


def noise(*, waypoints=_M["waypoints"], t_iter=_M["t_iter"], kf=_M["kf"], kl=_M["kl"], b=_M["b"], kxi=_M["kxi"],
        mode=_M["mode"], terminal=_M["terminal"], kf_ds=None, kl_sagittal=None, turn_angle=_M["turn_angle"],
        ds_share=_M["ds_share"], planar=_M["planar"], q_filter=_M["q_filter"], mass_error=_M["mass_error"],
        height_error=_M["height_error"], actuation_lag=_M["actuation_lag"], delay_samples=_M["delay_samples"],
        measurement=_M["measurement"], lowpass_cutoff=_M["lowpass_cutoff"], sample_time=_M["sample_time"],
        sigma=_D["noise"]["sigma"], force_lateral=_D["noise"]["force_lateral"], mass=_D["noise"]["mass"],
        touchdown_impulse_std=_D["noise"]["touchdown_impulse_std"],
        cop_offset_std=_D["noise"]["cop_offset_std"], noise_position=_D["noise"]["noise_position"],
        noise_velocity=_D["noise"]["noise_velocity"], route=_D["noise"]["route"], force=False):
    """Stationary statistics of the lateral learning loop under a white noise on the learner's
    error signal (``oilc noise --json``): ``stochastic_rms`` (the RMS of v_m - v_d [m]),
    ``rms_offset``, ``rms_commanded_error``, ``repetitive_residual``, ``expected_e_m_lateral``
    [m], ``spectral_radius``, ``per_waypoint`` (the JSON's records, one per waypoint) and
    ``data``, their fields as arrays (waypoint, rms_offset, rms_commanded_error,
    rms_measured_error, mean_offset, mean_commanded_error, mean_measured_error [m]).

    sigma: std of the noise per update [m]; force_lateral: a constant lateral push [N] on the
    mass [kg]; touchdown_impulse_std [N s], cop_offset_std [m], noise_position [m],
    noise_velocity [m/s]; route (CHOICES["route"]); the model keywords of :func:`eig`;
    force=True runs work refused for its cost estimate (ResourceLimitError naming waypoints)."""
    return Result("NoiseResult", _oilc.noise(**_given(locals())))


def frequency(*, waypoints=_M["waypoints"], t_iter=_M["t_iter"], kf=_M["kf"], kl=_M["kl"], b=_M["b"],
        kxi=_M["kxi"], mode=_M["mode"], terminal=_M["terminal"], kf_ds=None, kl_sagittal=None,
        turn_angle=_M["turn_angle"], ds_share=_M["ds_share"], planar=_M["planar"], q_filter=_M["q_filter"],
        mass_error=_M["mass_error"], height_error=_M["height_error"], actuation_lag=_M["actuation_lag"],
        delay_samples=_M["delay_samples"], measurement=_M["measurement"], lowpass_cutoff=_M["lowpass_cutoff"],
        sample_time=_M["sample_time"], points=_D["frequency"]["points"], force=False):
    """The repetitive-control view (``oilc frequency --json``): H = Q / P with the coefficients
    ``P``, ``Q`` (ascending powers), ``max_gain`` (max |H| on the unit circle) with
    ``max_gain_upper_bound``, ``theta_at_max`` [rad per waypoint], ``frequency_at_max`` [Hz],
    ``certified`` (rho < 1 guaranteed), ``h_stable``, ``spectral_radius``, ``poles`` (complex
    array) and ``data``, the samples on ``points`` angles as the columns of
    the command's --output CSV (theta [rad per waypoint], frequency_hz [Hz], magnitude [-],
    phase [rad]) and H (complex). The model keywords of :func:`eig`; force=True runs work refused
    for its cost estimate (ResourceLimitError naming waypoints)."""
    return Result("FrequencyResult", _oilc.frequency(**_given(locals())))


def fit(log, *, stage=_D["fit"]["stage"], b_initial=_D["fit"]["b_initial"], b=_D["fit"]["b"],
        max_delay=_D["fit"]["max_delay"], from_=None, to=None, sigmas=_D["fit"]["sigmas"],
        uncertainty_out=None):
    """Fits the DCM model and the plant to a log (``oilc fit --json``), the CSV that ``oilc
    simulate --trajectory-csv`` writes (t, v_c_x, v_c_y, xi_x, xi_y, x_x, x_y). The DCM stage:
    ``b``, ``b_std`` [s], ``d``, ``d_std`` [m]; the plant stage: ``kappa``, ``actuation_lag`` [s],
    ``delay_samples``, ``mass_error_equivalent``, ``plant_d`` [m], ``rms_per_delay`` (array [m]);
    the fields of a stage that did not run are None.

    stage (CHOICES["stage"]); b_initial: the DCM stage's first guess [s]; b: the model's b for
    the plant stage [s]; max_delay: delays tried [control samples]; from_, to: the window [s]
    (None: the whole log); uncertainty_out: writes the plant fit as a gains file's uncertainty
    block, sigmas standard deviations wide (sigmas applies to it only)."""
    arguments = _given(dict(locals(), uncertainty_out=_path(uncertainty_out)), "log")
    return Result("FitResult", _oilc.fit(_path(log), **arguments))
