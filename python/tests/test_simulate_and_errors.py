"""oilc.simulate against `oilc simulate --json` and its trajectory CSV; bad arguments raise
ValueError naming them where the command exits with status 2, and never crash."""
import csv
import math

import numpy as np
import pytest

import oilc
from conftest import cli_json, run_cli

CONFIG = {"walk": {"iterations": 3}, "disturbance": {"force_lateral": 30}}
SETS = ["--set", "walk.iterations=3", "--set", "disturbance.force_lateral=30"]


def test_simulate_is_the_commands_json_and_csv(tmp_path):
    r = oilc.simulate(CONFIG, decimation=10)
    j = cli_json("simulate", *SETS, "--trajectory-csv", tmp_path / "t.csv", "--decimation", 10)
    assert r.iterations == j["iterations"] and r.parameters == j["parameters"] and r.ticks == j["ticks"]
    np.testing.assert_array_equal(r.errors["e_m"], [it["e_m"] for it in j["iterations"]])
    with open(tmp_path / "t.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == r.trajectory["t"].size
    for name in ("v_m", "xi", "x"):
        for axis, col in enumerate("xyz"):
            np.testing.assert_allclose(r.trajectory[name][:, axis], [float(row[f"{name}_{col}"]) for row in rows],
                                       rtol=1e-9, atol=1e-12)
    # Dotted keys are the same configuration.
    same = oilc.simulate({"walk.iterations": 3, "disturbance.force_lateral": 30.0}, trajectory=False)
    assert same.iterations == r.iterations and "trajectory" not in same


def test_simulate_without_learning_keeps_the_error():
    # Independent of the learner: with ilc.enabled false the per-iteration error does not shrink,
    # with the learner (k_f = k_l = 1) it does.
    off = oilc.simulate({"walk": {"iterations": 4}, "disturbance": {"force_lateral": 30}, "ilc": {"enabled": False}},
                        trajectory=False)
    on = oilc.simulate({"walk": {"iterations": 4}, "disturbance": {"force_lateral": 30}}, trajectory=False)
    assert on.errors["e_m"][-1] < 0.5 * off.errors["e_m"][-1]


@pytest.mark.parametrize("call,name,flags", [
    (lambda: oilc.eig(t_iter=-1), "t_iter", ["eig", "--t-iter", -1]),
    (lambda: oilc.eig(waypoints=0), "waypoints", ["eig", "--waypoints", 0]),
    (lambda: oilc.eig(kf=math.nan), "kf", ["eig", "--kf", "nan"]),
    (lambda: oilc.eig(ds_share=2.0), "ds_share", ["eig", "--ds-share", 2]),
    (lambda: oilc.eig(turn_angle=400), "turn_angle", ["eig", "--turn-angle", 400]),
    (lambda: oilc.eig(mode="bogus"), "mode", ["eig", "--mode", "bogus"]),
    (lambda: oilc.eig(mass_error=-5), "mass_error", ["eig", "--mass-error", -5]),
    (lambda: oilc.boundary(kf=1, kl=1), "kf/kl", ["boundary", "--kf", 1, "--kl", 1]),
    (lambda: oilc.sweep(waypoints="1.5"), "waypoints", ["sweep", "--waypoints", 1.5, "--output", "/nonexistent/x.csv"]),
    (lambda: oilc.check({"learning": {"kf_ss": "x"}}), "learning.kf_ss", None),
    (lambda: oilc.check("/nonexistent/gains.yaml"), "gains", ["check", "--gains", "/nonexistent/gains.yaml"]),
    (lambda: oilc.simulate({"walk": {"t_ss": -1}}), "walk.t_ss", ["simulate", "--set", "walk.t_ss=-1"]),
    (lambda: oilc.simulate({"no_such": {"key": 1}}), "no_such.key", ["simulate", "--set", "no_such.key=1"]),
])
def test_bad_input_is_a_value_error_naming_it(call, name, flags):
    with pytest.raises(ValueError) as e:
        call()
    assert isinstance(e.value, oilc.InputError)
    assert e.value.parameter == name
    assert str(e.value).startswith(name + ": ")
    if flags is not None:
        p = run_cli(*flags, expect=2)  # the command refuses the same input with exit status 2
        assert p.stdout == ""


def test_out_of_range_message_states_the_range():
    with pytest.raises(oilc.InputError, match=r"ds_share: .*\[0\.01, 0\.99\]"):
        oilc.eig(ds_share=2.0)


def test_wrong_types_and_unknown_keywords():
    with pytest.raises(ValueError, match="waypoints"):
        oilc.eig(waypoints=2.5)
    # A wrong type is a TypeError naming the argument (not a ValueError).
    with pytest.raises(TypeError, match="^planar: "):
        oilc.eig(planar="yes")
    with pytest.raises(TypeError, match="^kl: "):
        oilc.eig(kl="1")
    with pytest.raises(TypeError, match="t_itre"):
        oilc.eig(t_itre=2.4)
    # After errors the module still works.
    assert oilc.eig(waypoints=1, kf=0.5, kl=0.5).spectral_radius < 1


def test_messages_name_keywords_not_flags():
    # The library's message names the command-line flag; from Python it names the keyword.
    with pytest.raises(oilc.InputError) as e:
        oilc.eig(delay_samples=3)
    assert e.value.parameter == "delay_samples" and "sample_time" in str(e.value) and "--" not in str(e.value)
    run_cli("eig", "--delay-samples", 3, expect=2)
