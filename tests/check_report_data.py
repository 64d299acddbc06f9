#!/usr/bin/python3
"""Checks the data behind the report (`oilc report --output DIR`): each figure's CSV has the
promised columns, finite numbers in their physical ranges and internally consistent values,
and each claim has a verdict and the numbers it was computed from. With the `oilc` binary as a
second argument, samples of the report's numbers are also recomputed by the commands a user would
run for them (eig by the dense route, noise, frequency, boundary) and must agree.
Usage: check_report_data.py DIR [OILC]
"""
import csv
import json
import math
import os
import subprocess
import sys

folder = sys.argv[1]
failures = []


def rows(name, header):
    with open(os.path.join(folder, name), newline="") as f:
        reader = csv.reader(f)
        got = next(reader)
        if got != header:
            failures.append(f"{name}: header {got}, expected {header}")
            return []
        out = [dict(zip(header, r)) for r in reader]
    if not out:
        failures.append(f"{name}: no rows")
    return out


def number(name, row, key, lo=-math.inf, hi=math.inf):
    try:
        v = float(row[key])
    except ValueError:
        failures.append(f"{name}: {key} = {row[key]!r} is not a number")
        return 0.0
    if not math.isfinite(v) or not lo <= v <= hi:
        failures.append(f"{name}: {key} = {v} outside [{lo}, {hi}]")
    return v


EIG = ["config", "waypoints", "t_iter", "T", "kf", "kl", "b", "kxi", "eig", "re", "im", "abs"]
for name in ["fig3_4.csv", "fig3_5.csv", "fig3_7.csv"]:
    for r in rows(name, EIG):
        a = number(name, r, "abs", 0.0)
        re, im = number(name, r, "re"), number(name, r, "im")
        if abs(math.hypot(re, im) - a) > 1e-9 * max(1.0, a):
            failures.append(f"{name}: |re + i im| != abs in config {r['config']}")
        number(name, r, "T", 0.0)
LOCUS = ["kl", "branch", "re", "im", "abs", "is_max"]
for name in ["fig3_6.csv", "fig3_8.csv"]:
    for r in rows(name, LOCUS):
        a = number(name, r, "abs", 0.0)
        if abs(math.hypot(number(name, r, "re"), number(name, r, "im")) - a) > 1e-9 * max(1.0, a):
            failures.append(f"{name}: |re + i im| != abs at k_l = {r['kl']}")
NOISE = ["mode", "kl", "predicted_rms_offset", "predicted_rms_commanded", "mc_rms_offset", "mc_lo", "mc_hi",
         "mc_rms_commanded", "mc_commanded_lo", "mc_commanded_hi", "asymptote_rms_offset"]
for r in rows("noise_vs_kl.csv", NOISE):
    for key in NOISE[2:]:
        number("noise_vs_kl.csv", r, key, 0.0, 1.0)
    for lo, mid, hi in [("mc_lo", "mc_rms_offset", "mc_hi"), ("mc_commanded_lo", "mc_rms_commanded", "mc_commanded_hi")]:
        if not float(r[lo]) <= float(r[mid]) <= float(r[hi]):
            failures.append(f"noise_vs_kl.csv: {mid} outside its interval at k_l = {r['kl']}")

PARETO = ["kl", "kf_ds", "converges", "worst_spectral_radius", "iterations_to_10x", "stochastic_rms", "on_front", "round"]
pareto_rows = rows("pareto_front.csv", PARETO)
for r in pareto_rows:
    rho = number("pareto_front.csv", r, "worst_spectral_radius", 0.0)
    if (r["converges"] == "1") != (rho < 1.0 and r["stochastic_rms"] != ""):
        failures.append(f"pareto_front.csv: converges flag wrong at k_l = {r['kl']}")
    if r["on_front"] == "1" and r["converges"] != "1":
        failures.append(f"pareto_front.csv: a diverging gain on the front at k_l = {r['kl']}")
# The front, recomputed here by brute force from the CSV's own numbers.
scored = [(float(r["worst_spectral_radius"]), float(r["stochastic_rms"]), r) for r in pareto_rows if r["converges"] == "1"]
for a, b, r in scored:
    dominated = any(c <= a and d <= b and (c < a or d < b) for c, d, _ in scored)
    if dominated == (r["on_front"] == "1"):
        failures.append(f"pareto_front.csv: on_front = {r['on_front']} at k_l = {r['kl']} is not what the numbers say")

REGION = ["kf", "kl", "spectral_radius", "stable", "rule_stable"]
for name in ["region_240_1.2.csv", "region_240_1.8.csv", "region_240_2.4.csv"]:
    for r in rows(name, REGION):
        rho = number(name, r, "spectral_radius", 0.0)
        if r["stable"] == "1" and not rho < 1.0:
            failures.append(f"{name}: stable cell with rho = {rho}")
        if (r["rule_stable"] == "1") != (abs(float(r["kf"]) - float(r["kl"])) < 1.0):
            failures.append(f"{name}: rule flag wrong at ({r['kf']}, {r['kl']})")
for r in rows("robust_region_2.4.csv", ["kf", "kl", "worst_spectral_radius", "stable", "rule_stable"]):
    if r["stable"] == "1" and not number("robust_region_2.4.csv", r, "worst_spectral_radius", 0.0) < 1.0:
        failures.append("robust_region_2.4.csv: stable cell with worst rho >= 1")
ITER = ["run", "iteration", "e_m", "e_c", "e_true"]
for name in ["sim_fig4_4.csv", "sim_fig4_5.csv"]:
    for r in rows(name, ITER):
        for key in ["e_m", "e_c", "e_true"]:
            number(name, r, key, 0.0, 10.0)  # average VRP errors [m]
for r in rows("robust_sensitivity.csv", ["gains", "mode", "error", "value", "spectral_radius"]):
    number("robust_sensitivity.csv", r, "spectral_radius", 0.0, 1e6)
for r in rows("robust_tolerance.csv", ["gains", "mode", "error", "direction", "limit", "within_range"]):
    number("robust_tolerance.csv", r, "limit")
PRE = ["run", "iteration", "e_m", "e_m_sagittal", "e_m_lateral", "e_true"]
pre_runs = {}
for r in rows("prelearn_fig4_6.csv", PRE):
    for key in PRE[2:]:
        number("prelearn_fig4_6.csv", r, key, 0.0, 10.0)  # average VRP errors [m]
    pre_runs.setdefault(r["run"], []).append(float(r["e_m"]))
if len(pre_runs) != 3 or len({len(v) for v in pre_runs.values()}) != 1:
    failures.append(f"prelearn_fig4_6.csv: expected 3 runs of equal length, got {sorted(pre_runs)}")
for r in rows("prelearn_lifted.csv", ["run", "iteration", "simulated_e_m_lateral", "lifted_e_m_lateral"]):
    sim = number("prelearn_lifted.csv", r, "simulated_e_m_lateral", 0.0, 10.0)
    lif = number("prelearn_lifted.csv", r, "lifted_e_m_lateral", 0.0, 10.0)
    if abs(sim - lif) > 0.05 * sim:
        failures.append(f"prelearn_lifted.csv: lifted model {lif} vs simulation {sim} ({r['run']}, {r['iteration']})")
for r in rows("prelearn_delta_v.csv", ["series", "waypoint", "t", "sagittal", "lateral"]):
    for key in ["t", "sagittal", "lateral"]:
        number("prelearn_delta_v.csv", r, key, -1.0, 100.0)

QF = ["smoothing_ms", "q_filter", "worst_spectral_radius", "worst_mass_error", "worst_actuation_lag",
      "nominal_spectral_radius", "nominal_spectral_radius_section41", "repetitive_residual", "stochastic_rms",
      "rms_offset"]
with open(os.path.join(folder, "q_filter.csv.json")) as f:
    qf_meta = json.load(f)["parameters"]
qf_rows = rows("q_filter.csv", QF)
qf_box = qf_meta["box"]
for r in qf_rows:
    for key in ["worst_spectral_radius", "nominal_spectral_radius", "nominal_spectral_radius_section41"]:
        number("q_filter.csv", r, key, 0.0, 1e6)
    for key in ["repetitive_residual", "stochastic_rms", "rms_offset"]:
        number("q_filter.csv", r, key, 1e-9, 1.0)  # [m], nonzero under the push and the noise
    number("q_filter.csv", r, "worst_mass_error", *qf_box["mass_error"])
    number("q_filter.csv", r, "worst_actuation_lag", *qf_box["actuation_lag"])
    # The smoothing time is the window's standard deviation dt_ILC sqrt(w / 2).
    tau = number("q_filter.csv", r, "smoothing_ms", 0.0) * 1e-3
    if abs(qf_meta["dt_ilc"] * math.sqrt(int(r["q_filter"]) / 2.0) - tau) > 1e-12:
        failures.append(f"q_filter.csv: w = {r['q_filter']} is not the smoothing time {r['smoothing_ms']} ms")
    # The box holds the nominal plant: its worst case is no better than the nominal rho.
    if float(r["worst_spectral_radius"]) < float(r["nominal_spectral_radius"]) - 1e-12:
        failures.append(f"q_filter.csv: worst rho below the nominal one at w = {r['q_filter']}")
if qf_rows and float(qf_rows[0]["smoothing_ms"]) != 0.0:
    failures.append("q_filter.csv: the first row is not the unfiltered learner")
for a, b in zip(qf_rows, qf_rows[1:]):
    if not float(a["smoothing_ms"]) < float(b["smoothing_ms"]):
        failures.append("q_filter.csv: smoothing times not increasing")
    # More smoothing: more robust (a smaller worst rho), more residual (less of the fast profile kept).
    if not float(b["worst_spectral_radius"]) < float(a["worst_spectral_radius"]):
        failures.append(f"q_filter.csv: worst rho does not fall from w = {a['q_filter']} to {b['q_filter']}")
    if not float(b["repetitive_residual"]) > float(a["repetitive_residual"]):
        failures.append(f"q_filter.csv: residual does not grow from w = {a['q_filter']} to {b['q_filter']}")

FREQ = ["theta", "frequency_hz", "magnitude", "phase", "re", "im"]
for stem in ["frequency_kl0.5", "frequency_kl1", "frequency_kl1.4", "frequency_kl1.8", "frequency_kl0.5_mismatch",
             "frequency_kl1_mismatch"]:
    name = stem + ".csv"
    with open(os.path.join(folder, name + ".json")) as f:
        meta = json.load(f)
    dt = meta["parameters"]["t_iter"] / meta["parameters"]["waypoints"]
    peak, thetas = 0.0, []
    for r in rows(name, FREQ):
        theta, mag = number(name, r, "theta", 0.0, math.pi + 1e-12), number(name, r, "magnitude", 0.0)
        re, im = number(name, r, "re"), number(name, r, "im")
        if abs(math.hypot(re, im) - mag) > 1e-9 * max(1.0, mag):
            failures.append(f"{name}: |re + i im| != magnitude at theta = {theta}")
        if abs(number(name, r, "frequency_hz", 0.0) - theta / (2 * math.pi * dt)) > 1e-9:
            failures.append(f"{name}: frequency is not theta / (2 pi dt_ILC) at theta = {theta}")
        peak = max(peak, mag)
        thetas.append(theta)
    if thetas and (thetas[0] != 0.0 or abs(thetas[-1] - math.pi) > 1e-12):
        failures.append(f"{name}: the angles do not span [0, pi]")
    # The sidecar's maximum is refined beyond the samples: never below them.
    if peak > meta["max_gain"] + 1e-12:
        failures.append(f"{name}: a sample {peak} above the reported max |H| {meta['max_gain']}")
    # The certificate is sufficient: certified means max |H| < 1 and rho < 1.
    if meta["certified"] and not (meta["max_gain"] < 1.0 and meta["spectral_radius"] < 1.0):
        failures.append(f"{name}: certified with max |H| {meta['max_gain']}, rho {meta['spectral_radius']}")

with open(os.path.join(folder, "claims.json")) as f:
    claims = json.load(f)
if len(claims) < 15:
    failures.append(f"claims.json: {len(claims)} claims")
for c in claims:
    for key in ["id", "source", "statement", "measured", "verdict", "command"]:
        if not c.get(key):
            failures.append(f"claim {c.get('id')}: empty {key}")
    if not any(ch.isdigit() for ch in c.get("measured", "")):
        failures.append(f"claim {c.get('id')}: the measured text holds no number")


def oilc_json(*args):
    p = subprocess.run([sys.argv[2], *map(str, args), "--json"], capture_output=True, text=True, timeout=600)
    if p.returncode != 0:
        failures.append(f"oilc {' '.join(map(str, args))}: exit {p.returncode}: {p.stderr.strip()[:200]}")
        return None
    return json.loads(p.stdout)


def dense_rho(n, t_iter, kf, kl):
    j = oilc_json("eig", "--no-norms", "--method", "dense", "--waypoints", n, "--t-iter", repr(t_iter), "--kf",
                  repr(kf), "--kl", repr(kl))
    return j["spectral_radius"] if j else math.nan


def agree(what, report, command, rel=1e-9, scale=1e-300):
    """Equal to `rel` relative, or to `rel` times `scale` where the value is smaller (an eigenvalue's
    accuracy is relative to the matrix, not to a small modulus)."""
    if not abs(report - command) <= rel * max(abs(command), scale):
        failures.append(f"{what}: the report has {report!r}, the command {command!r}")


if len(sys.argv) > 2:
    checked = 0
    # Spectra of Figures 3.4 and 3.7: the largest |lambda| of a configuration, every 60th.
    for name in ["fig3_4.csv", "fig3_7.csv"]:
        largest = {}
        for r in rows(name, EIG):
            key = (int(float(r["waypoints"])), float(r["t_iter"]), float(r["kf"]), float(r["kl"]))
            largest[key] = max(largest.get(key, 0.0), float(r["abs"]))
        for key in sorted(largest)[::60]:
            agree(f"{name} {key}", largest[key], dense_rho(*key), scale=1.0)
            checked += 1
    # The largest branch of the 240-waypoint locus at five gains.
    locus = [r for r in rows("fig3_8.csv", LOCUS) if r["is_max"] == "1"]
    for r in locus[:: max(1, len(locus) // 4)]:
        agree(f"fig3_8.csv k_l = {r['kl']}", float(r["abs"]), dense_rho(240, 2.4, 1.0, float(r["kl"])), scale=1.0)
        checked += 1
    # Cells of a stability map.
    region = rows("region_240_1.2.csv", REGION)
    for r in region[:: max(1, len(region) // 4)]:
        agree(f"region_240_1.2.csv ({r['kf']}, {r['kl']})", float(r["spectral_radius"]),
              dense_rho(240, 1.2, float(r["kf"]), float(r["kl"])), scale=1.0)
        checked += 1
    # The noise prediction of every third row against `oilc noise` with the sidecar's settings.
    with open(os.path.join(folder, "noise_vs_kl.csv.json")) as f:
        npar = json.load(f)["parameters"]
    for r in rows("noise_vs_kl.csv", NOISE)[::3]:
        j = oilc_json("noise", "--waypoints", npar["waypoints"], "--t-iter", repr(npar["t_iter"]), "--kf",
                      repr(npar["kf"]), "--kl", r["kl"], "--mode", r["mode"], "--sample-time", repr(npar["dt_s"]),
                      "--mass-error", repr(npar["mass_error"]), "--sigma", repr(npar["sigma"]))
        if j:
            agree(f"noise_vs_kl.csv {r['mode']} k_l {r['kl']} rms_offset", float(r["predicted_rms_offset"]),
                  j["rms_offset"], 1e-12)
            agree(f"noise_vs_kl.csv {r['mode']} k_l {r['kl']} rms_commanded", float(r["predicted_rms_commanded"]),
                  j["rms_commanded_error"], 1e-12)
            checked += 1
    # A frequency figure's maximum and radius against `oilc frequency`.
    with open(os.path.join(folder, "frequency_kl1.csv.json")) as f:
        meta = json.load(f)
    par = meta["parameters"]
    j = oilc_json("frequency", "--waypoints", par["waypoints"], "--t-iter", repr(par["t_iter"]), "--kf",
                  repr(par["kf_ss"]), "--kl", repr(par["kl_lateral"]))
    if j:
        agree("frequency_kl1.csv.json max_gain", meta["max_gain"], j["max_gain"], 1e-12)
        agree("frequency_kl1.csv.json spectral_radius", meta["spectral_radius"], j["spectral_radius"], 1e-12)
        checked += 1
    # The 240-waypoint boundary that Figure 3.8's claim cites, against `oilc boundary`.
    j = oilc_json("boundary", "--waypoints", 240, "--t-iter", 2.4, "--kf", 1)
    fig38 = [c for c in claims if c.get("id") == "fig3.8"]
    if j and fig38:
        values = {v["key"]: v["value"] for v in fig38[0].get("values", [])}
        if "upper_crossing_240" not in values:
            failures.append(f"claim fig3.8 has no upper_crossing_240: {sorted(values)}")
        else:
            agree("claim fig3.8 upper_crossing_240", values["upper_crossing_240"], j["intervals"][0][1], 1e-10)
            checked += 1
    if checked < 15:
        failures.append(f"only {checked} report numbers recomputed by the commands")
    print(f"report numbers recomputed by the commands: {checked}")

if failures:
    print("\n".join(failures[:40]))
    sys.exit(1)
print(f"report data ok: {len(claims)} claims")
