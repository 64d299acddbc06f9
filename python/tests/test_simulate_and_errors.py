"""oilc.simulate against `oilc simulate --json` and its trajectory CSV; bad arguments raise
ValueError naming them where the command exits with status 2, and never crash."""
import csv
import math

import numpy as np
import pytest

import oilc
from conftest import cli_json, run_cli

CONFIG = {"walking": {"iterations": 3}, "disturbance": {"force_lateral": 30}}
SETS = ["--set", "walking.iterations=3", "--set", "disturbance.force_lateral=30"]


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
    same = oilc.simulate({"walking.iterations": 3, "disturbance.force_lateral": 30.0}, trajectory=False)
    assert same.iterations == r.iterations and "trajectory" not in same


def test_simulate_without_learning_keeps_the_error():
    # Independent of the learner: with learning.enabled false the per-iteration error does not shrink,
    # with the learner (k_f = k_l = 1) it does.
    off = oilc.simulate({"walking": {"iterations": 4}, "disturbance": {"force_lateral": 30}, "learning": {"enabled": False}},
                        trajectory=False)
    on = oilc.simulate({"walking": {"iterations": 4}, "disturbance": {"force_lateral": 30}}, trajectory=False)
    assert on.errors["e_m"][-1] < 0.5 * off.errors["e_m"][-1]


def test_old_key_names_give_the_keys_results_with_one_note(capfd):
    # docs/configuration.md, "Old key names": walk.* and ilc.* of simulate, learning.turn_angle of
    # a gains file, each read as its key, with one note on stderr (the C++ library writes it).
    old = oilc.simulate({"walk": {"iterations": 3}, "ilc.kl_lateral": 0.5}, trajectory=False)
    notes = capfd.readouterr().err
    new = oilc.simulate({"walking": {"iterations": 3}, "learning.kl_lateral": 0.5}, trajectory=False)
    assert capfd.readouterr().err == ""
    assert old.parameters == new.parameters and np.array_equal(old.errors["e_m"], new.errors["e_m"])
    assert notes.count("`walk.iterations` is the old name of `walking.iterations`") == 1
    assert notes.count("`ilc.kl_lateral` is the old name of `learning.kl_lateral`") == 1
    turned = oilc.check({"learning": {"turn_angle": 20}}, norms=False)
    assert "`learning.turn_angle` is the old name of `walking.turn_angle`" in capfd.readouterr().err
    assert turned.model == oilc.check({"walking": {"turn_angle": 20}}, norms=False).model
    assert turned.model["turn_angle_deg"] == 20
    with pytest.raises(oilc.InputError) as e:  # a key and its old name with different values
        oilc.simulate({"walking.t_ss": 0.7, "walk": {"t_ss": 0.8}})
    assert e.value.parameter == "walk.t_ss" and "`walking.t_ss`" in str(e.value)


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
    (lambda: oilc.simulate({"walking": {"t_ss": -1}}), "walking.t_ss", ["simulate", "--set", "walking.t_ss=-1"]),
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
