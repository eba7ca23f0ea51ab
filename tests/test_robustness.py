"""The robustness study (scara.experiments.robustness): the plants it draws, the runs, the statistics."""

import logging
import math

import numpy as np
import pandas as pd
import pytest

from scara import experiments, study
from scara.errors import ScaraValueError
from scara.experiments import robustness as rb
from scara.experiments.joint_control import FRICTION


@pytest.fixture(scope="module", autouse=True)
def _warm():
    rb.warm_kernels()


def test_uncertainty_states_seventeen_parameters_with_the_chapters_friction():
    assert len(rb.UNCERTAINTY) == 17 and rb.PARAMETERS[0] == "payload"
    assert rb.UNCERTAINTY["payload"][2:5] == (0.0, 8.0, "kg")
    for i in range(4):
        assert rb.UNCERTAINTY[f"m_scale_{i + 1}"][2:4] == (0.8, 1.2)
        assert rb.UNCERTAINTY[f"I_scale_{i + 1}"][2:4] == (0.8, 1.2)
        assert rb.UNCERTAINTY[f"viscous_{i + 1}"][2:4] == (0.0, 2.0 * FRICTION["viscous"][i])
        assert rb.UNCERTAINTY[f"coulomb_{i + 1}"][2:4] == (0.0, 2.0 * FRICTION["coulomb"][i])
    assert rb.UNCERTAINTY["coulomb_3"].unit == "N" and rb.UNCERTAINTY["coulomb_1"].unit == "N m"


def test_plants_lie_in_the_box_one_per_stratum_of_every_parameter():
    n = 64
    plants = rb.draw_plants(n, seed=3)
    assert plants.shape == (n, 17) and list(plants.columns) == list(rb.PARAMETERS)
    for name, u in rb.UNCERTAINTY.items():
        x = (plants[name].to_numpy() - u.low) / (u.high - u.low)
        assert x.min() >= 0.0 and x.max() < 1.0
        # Latin hypercube: the n draws of each parameter fall one in each of its n equal strata
        assert sorted(np.floor(x * n).astype(int)) == list(range(n)), name
    assert rb.draw_plants(n, seed=3).equals(plants)
    assert not np.array_equal(rb.draw_plants(n, seed=4).to_numpy(), plants.to_numpy())


@pytest.mark.parametrize("controller, chapter", [
    ("computed_torque", lambda d: experiments.path_tracking("computed_torque", payload=4.0, duration=d)),
    ("robust", lambda d: experiments.robust_control(payload=4.0, duration=d)),
    ("adaptive", lambda d: experiments.adaptive_control(K_pi="payload", payload=4.0, duration=d)),
])
def test_the_nominal_plant_runs_the_chapters_experiment(controller, chapter):
    """Payload 4 kg, scales 1, no friction: the same run as the chapter's, to the last bit."""
    r, c = rb.uncertain_run(controller, duration=3.0), chapter(3.0)
    for field in ("q", "qd", "tau", "x"):
        assert np.array_equal(getattr(r, field), getattr(c, field)), field


def test_a_heavier_wrist_is_the_same_plant_as_more_payload():
    """The payload is a point mass on the wrist's axis: scaling the 1 kg wrist by 1.2 adds 0.2 kg of payload."""
    a = rb.uncertain_run("computed_torque", payload=3.0, m_scale_4=1.2, duration=2.0)
    b = rb.uncertain_run("computed_torque", payload=3.2, duration=2.0)
    assert np.allclose(a.q, b.q, rtol=0, atol=1e-12)
    c = rb.uncertain_run("computed_torque", payload=3.0, duration=2.0)
    assert abs(c.q[-1, 2] - b.q[-1, 2]) > 1e-4  # while 0.2 kg less does move the stage (by about 0.6 mm)


def test_friction_reaches_the_plant():
    """Viscous friction on joint 3 alone: the stage force differs by about b qd_3 while it moves."""
    a = rb.uncertain_run("computed_torque", duration=2.0)
    b = rb.uncertain_run("computed_torque", viscous_3=10.0, duration=2.0)
    moving = np.abs(a.qd[:, 2]) > 0.01
    extra = b.tau[moving, 2] - a.tau[moving, 2]
    # computed torque pushes back the friction it does not know through its PD part: the extra force is of
    # the size of b qd_3 (within a factor 2 once the loop has reacted), never of the other sign for long
    assert np.median(extra / (10.0 * a.qd[moving, 2])) == pytest.approx(1.0, abs=0.5)


def _table(controllers, metric, groups):
    rows = []
    for c, values in zip(controllers, groups):
        for v in values:
            rows.append({"controller": c, metric: v, "outcome": "ok" if np.isfinite(v) else "diverged"})
    return pd.DataFrame(rows)


def _wilson(k, n, z=1.959963984540054):
    centre = (k + z * z / 2) / (n + z * z)
    half = z / (n + z * z) * math.sqrt(k * (n - k) / n + z * z / 4)
    return centre - half, centre + half


def test_spec_probability_counts_and_wilson_interval():
    rows = _table(["a", "b"], "position_max", [[5e-4, 2e-3, 9e-4, np.nan, 1e-3], [1e-4] * 8])
    p = rb.spec_probability(rows)
    assert list(p["controller"]) == ["a", "b"]
    assert list(p["runs"]) == [5, 8] and list(p["met"]) == [3, 8]  # 1e-3 itself meets, the diverged run does not
    assert p["probability"][0] == 0.6 and p["probability"][1] == 1.0
    for i, (k, n) in enumerate([(3, 5), (8, 8)]):
        lo, hi = _wilson(k, n)
        assert p["low"][i] == pytest.approx(lo, abs=1e-12) and p["high"][i] == pytest.approx(hi, abs=1e-12)
    assert p["high"][1] == pytest.approx(1.0, abs=1e-12) and p["low"][1] == pytest.approx(8 / (8 + 1.96**2), 1e-3)
    strict = rb.spec_probability(rows, spec=6e-4)
    assert list(strict["met"]) == [1, 8]


def test_parameter_influence_against_hand_ranks():
    rows = pd.DataFrame({
        "controller": ["a"] * 5, "payload": [1.0, 2.0, 3.0, 4.0, 5.0], "coulomb_1": [5.0, 4.0, 3.0, 2.0, 1.0],
        "viscous_2": [1.0, 5.0, 2.0, 4.0, 3.0], "position_max": [0.1, 0.3, 0.2, 0.5, 0.4], "outcome": ["ok"] * 5,
    })
    inf = rb.parameter_influence(rows)
    rho = dict(zip(inf["parameter"], inf["rho"]))
    # ranks of the metric 1 3 2 5 4: against 1..5, d = 0 1 -1 1 -1, rho = 1 - 6 * 4 / (5 * 24) = 0.8
    assert rho["payload"] == pytest.approx(0.8, abs=1e-12) and rho["coulomb_1"] == pytest.approx(-0.8, abs=1e-12)
    # against 1 5 2 4 3: d = 0 -2 0 1 1, rho = 1 - 6 * 6 / 120 = 0.7
    assert rho["viscous_2"] == pytest.approx(0.7, abs=1e-12)
    assert list(inf["parameter"])[2] == "viscous_2"  # sorted by |rho|
    assert inf["p_value"].between(0, 1).all()
    # a diverged run ranks above every finite error: with the first plant diverged the metric's ranks are
    # 5 2 1 4 3, d = -4 0 2 0 2 against the payload's, rho = 1 - 6 * 24 / 120 = -0.2
    rows.loc[0, ["position_max", "outcome"]] = [np.nan, "diverged"]
    rho = dict(zip(*rb.parameter_influence(rows)[["parameter", "rho"]].to_numpy().T))
    assert rho["payload"] == pytest.approx(-0.2, abs=1e-12)


@pytest.fixture(scope="module")
def study_rows():
    """A small real study: 6 plants x 3 controllers, 1.5 s each, on a local cluster of two workers."""
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None,
                      silence_logs=logging.ERROR) as cluster, Client(cluster, set_as_default=False) as client:
        yield rb.robustness_study(n_plants=6, seed=5, duration=1.5, client=client, progress=False)


def test_the_study_runs_every_controller_on_the_same_plants(study_rows):
    rows = study_rows
    assert len(rows) == 18 and list(rows.index) == list(range(18))
    assert list(rows["controller"]) == ["computed_torque"] * 6 + ["robust"] * 6 + ["adaptive"] * 6
    assert list(rows.columns) == ["controller", *rb.PARAMETERS, "duration", *rb.STUDY_METRICS, "outcome", "seconds"]
    assert (rows["outcome"] == "ok").all() and (rows["duration"] == 1.5).all()
    plants = rb.draw_plants(6, seed=5).to_numpy()
    for k in range(3):
        assert np.array_equal(rows[list(rb.PARAMETERS)].to_numpy()[6 * k : 6 * k + 6], plants)


def test_every_row_of_the_study_is_the_serial_run(study_rows):
    """The workers ran the same code on the same inputs: the metrics of a serial run are equal, exactly."""
    for _, row in study_rows.iterrows():
        r = rb.rerun(row)
        assert r.t[-1] == 1.5
        assert [study.METRICS[m].function(r) for m in rb.STUDY_METRICS] == [row[m] for m in rb.STUDY_METRICS]


def test_worst_plant_is_the_largest_error_and_a_diverged_run_is_worse(study_rows):
    rows = study_rows.copy()
    for c in rb.CONTROLLERS:
        worst = rb.worst_plant(rows, c)
        group = rows[rows["controller"] == c]
        assert worst["position_max"] == group["position_max"].max() and worst["controller"] == c
        assert rb.worst_plant(rows, c, metric="torque_peak_3")["torque_peak_3"] == group["torque_peak_3"].max()
    # computed torque's error is the unmodelled stage weight over its stiffness: its worst plant has the
    # heaviest stage (payload + the mass errors of links 3 and 4), 2.9 mm per kg
    dm = rows["payload"] + 3.0 * (rows["m_scale_3"] - 1) + (rows["m_scale_4"] - 1)
    ct = rows["controller"] == "computed_torque"
    assert rb.worst_plant(rows, "computed_torque").name == dm[ct].idxmax()
    assert rows.loc[ct, "position_max"].max() == pytest.approx(dm[ct].max() * 9.81 / (8.474 * 400.0), rel=0.05)
    rows.loc[16, ["position_max", "outcome"]] = [np.nan, "diverged"]
    assert rb.worst_plant(rows, "adaptive").name == 16


@pytest.mark.parametrize("call, name", [
    (lambda: rb.robustness_study(n_plants=0), "n_plants"),
    (lambda: rb.robustness_study(n_plants=2.0), "n_plants"),
    (lambda: rb.robustness_study(n_plants=True), "n_plants"),
    (lambda: rb.robustness_study(n_plants=2, controllers=("pd_gravity",)), "controllers"),
    (lambda: rb.robustness_study(n_plants=2, controllers=()), "controllers"),
    (lambda: rb.uncertain_run("pd_gravity"), "controller"),
    (lambda: rb.uncertain_run(payload=9.0), "payload"),
    (lambda: rb.uncertain_run(m_scale_2=True), "m_scale_2"),
    (lambda: rb.uncertain_run(coulomb_3="1"), "coulomb_3"),
    (lambda: rb.draw_plants(0), "n"),
    (lambda: rb.spec_probability(_table(["a"], "position_max", [[1e-3]]), spec=0.0), "spec"),
    (lambda: rb.spec_probability(_table(["a"], "position_max", [[1e-3]]), spec=-1e-3), "spec"),
    (lambda: rb.spec_probability(_table(["a"], "position_max", [[1e-3]]), metric="nope"), "metric"),
    (lambda: rb.parameter_influence(_table(["a"], "position_max", [[1e-3]]), metric="torque"), "metric"),
    (lambda: rb.worst_plant(_table(["a"], "position_max", [[1e-3]]), "robust"), "controller"),
    (lambda: rb.spec_probability([{"controller": "a"}]), "rows"),
    (lambda: rb.rerun({"controller": "robust"}), "row"),
])
def test_bad_input_names_the_argument(call, name):
    with pytest.raises(ScaraValueError, match=rf"^{name}\b"):
        call()
