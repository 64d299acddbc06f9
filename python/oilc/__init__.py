"""oilc: analysis of VRP-OILC, the online iterative learning control of the Virtual Repellent
Point for DCM-based biped walking, from Python (docs/python.md).

Every function does what the `oilc` command of the same name does, with the command's options
as keyword arguments ('-' written '_', e.g. ``t_iter`` for ``--t-iter``, ``from_`` for
``--from``), and returns a :class:`Result` whose fields are the names of the command's JSON
output; eigenvalues, branches, maps and trajectories are numpy arrays.

Bad input raises :class:`InputError` (a ``ValueError``) naming the argument and its allowed
range, as the command exits with status 2; an unknown keyword is a ``TypeError``. A result that
cannot be computed trustworthily raises :class:`NumericalError` (a ``RuntimeError``).
"""

import json
import os
import tempfile

import numpy as np

from . import _oilc
from ._oilc import InputError, NumericalError, __version__

__all__ = [
    "Result", "InputError", "NumericalError", "eig", "iteration_matrix", "boundary", "sweep",
    "region", "locus", "fixed_point", "simulate", "check", "__version__",
]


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
            if isinstance(v, np.ndarray):
                return f"array(shape={v.shape}, dtype={v.dtype})"
            if isinstance(v, (dict, list)) and len(repr(v)) > 60:
                return f"{type(v).__name__}(len={len(v)})"
            return repr(v)
        body = ", ".join(f"{k}={short(v)}" for k, v in self._fields.items())
        return f"{self._kind}({body})"


def eig(**model):
    """Spectrum of the iteration matrix (``oilc eig --json``): ``spectral_radius``,
    ``eigenvalues`` (complex array, decreasing modulus), ``norm2``, ``transient_peak``, ...

    Keywords: waypoints=240, t_iter=2.4 [s], kf=1, kl=1, b=0.3112 [s], kxi=4 [1/s], mode,
    terminal, kf_ds, kl_sagittal, turn_angle [deg], ds_share, planar, mass_error, height_error
    [m], actuation_lag [s], delay_samples, measurement, lowpass_cutoff [Hz], sample_time [s],
    method='auto'|'dense'|'poly', norms=True, max_power=400."""
    return Result("EigResult", _oilc.eig(**model))


def iteration_matrix(**model):
    """The lifted iteration matrix A as a 2-D numpy array (the model keywords of :func:`eig`)."""
    return _oilc.iteration_matrix(**model)


def boundary(**options):
    """Stable gain intervals (``oilc boundary --json``): give kf (k_l free) or kl (k_f free);
    ``intervals`` is a list of (lo, hi). range=(-5, 5), tolerance=1e-9; with
    critical_t_iter=True and both gains, the T_iter crossings in t_range=(0.01, 10) [s]."""
    return Result("BoundaryResult", _oilc.boundary(**options))


def _read_sweep(csv_path):
    with open(csv_path + ".json", encoding="utf-8") as f:
        sidecar = json.load(f)
    with open(csv_path, encoding="utf-8") as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(csv_path, delimiter=",", skiprows=1, ndmin=2)
    columns = {name: data[:, i] for i, name in enumerate(header)}
    for name in ("config", "waypoints", "eig", "transient_peak_power"):
        if name in columns:
            columns[name] = columns[name].astype(np.int64)
    fields = dict(sidecar)
    fields["axes"] = {name: np.asarray(a["values"], dtype=float) for name, a in sidecar["swept"].items()}
    fields["data"] = columns
    return fields


def sweep(output=None, **options):
    """A sweep over a grid (``oilc sweep``): each of waypoints, t_iter (or t), kf, kl, b, kxi is
    a number, a list or the CLI's 'FROM:TO:STEP'. ``data`` maps each CSV column to an array,
    ``axes`` each swept parameter to its values; the other fields are the JSON sidecar's. With
    ``output`` the CSV and its sidecar are also kept there (byte for byte the command's)."""
    if output is not None:
        path = os.fspath(output)
        _oilc.sweep_to(path, **options)
        return Result("SweepResult", _read_sweep(path))
    with tempfile.TemporaryDirectory(prefix="oilc-sweep-") as d:
        path = os.path.join(d, "sweep.csv")
        _oilc.sweep_to(path, **options)
        return Result("SweepResult", _read_sweep(path))


def region(**options):
    """The (k_f, k_l) map against the rule |k_f - k_l| < 1 (``oilc region --json``):
    ``spectral_radius[i, j]`` at (``kf_values[i]``, ``kl_values[j]``), ``marginal`` likewise,
    and the command's counts and areas. kf='0:1.5:0.01', kl='-1:2.5:0.01', robust=a gains dict
    or file with an uncertainty block, plus the model keywords of :func:`eig` except kf, kl."""
    return Result("RegionResult", _oilc.region(**options))


def locus(**options):
    """Eigenvalue branches over kl, kf or t_iter (``oilc locus``): ``parameters`` (steps),
    ``branches`` (complex, branch x step), ``max_branch`` (the branch of largest modulus per
    step), ``crossings`` of the unit circle. over='kl', from_=-1.2, to=2.2, steps=341."""
    r = _oilc.locus(**options)
    steps = np.arange(r["parameters"].size)
    r["max_eigenvalue"] = r["branches"][r["max_branch"], steps] if steps.size else np.array([], complex)
    return Result("LocusResult", r)


def fixed_point(**options):
    """Converged VRP offsets under a constant lateral force by every route
    (``oilc fixed-point --json``): ``closed_form``, ``lifted``, ``sparse``, ``simulated``
    (each with v_m, v_c [m]), ``converges``. waypoints=1, force_lateral=30 [N], mass=77.5 [kg],
    sim_dt=1e-4 [s], simulation=True, plus the model keywords of :func:`eig`."""
    return Result("FixedPointResult", _oilc.fixed_point(**options))


def simulate(config=None, trajectory=True, decimation=1):
    """Closed-loop point-mass walking with the learner (``oilc simulate --json``). ``config``:
    a dict of configuration keys, nested ({'disturbance': {'force_lateral': 30}}) or dotted
    ({'disturbance.force_lateral': 30}), or the path of a YAML file. ``iterations`` as in the
    JSON, ``errors`` the same per iteration as arrays, ``trajectory`` t [s] and (samples x 3)
    arrays v_d, v_l, v_c, v_m, xi_d, xi_l, xi, x [m]."""
    return Result("SimulationResult", _oilc.simulate(config, trajectory=trajectory, decimation=decimation))


def check(gains, margin=0.0):
    """The gain check of ``oilc check --json``: ``gains`` is a dict of gains-file keys (nested
    or dotted, e.g. {'learning': {'kf_ss': 0.8}}) or a gains file's path. ``r["pass"]`` (also
    ``r.passed``), ``spectral_radius``, ``marginal``, ``worst_spectral_radius`` with a box."""
    r = _oilc.check(gains, margin=margin)
    r["passed"] = r["pass"]
    return Result("CheckResult", r)
