"""Physics and behaviour of the sled run."""
import json
import math
import os
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
import yaml

from conftest import ROOT, make_cfg, sled

DV = 15 / 3.6
SHORT = ("solver.duration=0.1",)  # the whole pulse, not the rebound


def test_pulse_delivers_its_velocity_change_to_the_occupant():
    r = sled()
    df = r.channels
    assert df["sled_dv"].iloc[-1] == pytest.approx(DV, rel=2e-3)
    # momentum balance of the occupant in the sled frame: seat impulse minus the inertial impulse
    m = 77.5  # kg, this occupant's total mass (Part 572 E masses, RID neck)
    t = df["t"].to_numpy()
    impulse = np.trapezoid(df["seat_fx"] - m * df["sled_ax"], t)
    dp = m * (df["occ_vx"].iloc[-1] - df["occ_vx"].iloc[0])
    assert dp == pytest.approx(impulse, rel=0.02, abs=2.0)
    # the seat has brought the occupant up to the sled's speed (plus some rebound), in the ground frame
    v_abs = df["occ_vx"].iloc[-1] + df["sled_dv"].iloc[-1]
    assert 0.9 * DV < v_abs < 1.6 * DV


def test_settled_occupant_stays_at_rest_without_pulse():
    r = sled("pulse.scale=0", "solver.duration=0.15")
    df = r.channels
    assert np.ptp(df["head_x"]) < 1e-3 and np.ptp(df["head_z"]) < 1e-3
    assert np.abs(df["head_torso_angle"]).max() < 0.2
    assert np.abs(df["recliner_rot"]).max() < 0.05
    assert (df["energy_dissipated"] >= -0.05).all() and (np.abs(df["energy_balance"]) < 0.05).all()


def test_sign_conventions_at_rest_and_under_load():
    r = sled()
    df = r.channels
    head_weight = 4.54 * 9.81
    # at rest the neck carries the head weight in compression: SAE J211 Fz negative
    assert df["oc_fz"].iloc[0] == pytest.approx(-head_weight * math.cos(0.0), rel=0.15)
    loading = df[(df.t > 0.05) & (df.t < 0.1)]
    assert loading["t1_ax"].max() > 3 * 9.81  # the seatback pushes T1 forward: +x
    assert loading["c7t1_fx_cfc1000"].max() > 50  # the torso drives the neck base forward: +Fx
    assert df["recliner_rot"].max() > 1.0  # the seatback rotates rearward: positive
    peak = df.loc[df["head_torso_angle"].idxmax()]
    assert peak["head_torso_angle"] > 5 and peak["c7t1_my_cfc600"] < 0  # extension: My negative
    for c in [c for c in df.columns if c.startswith("f_")]:
        assert (df[c] >= 0).all()


def test_recliner_yields_at_its_yield_moment_and_keeps_its_set():
    soft = sled("k_joint=soft").channels
    stiff = sled("k_joint=stiff").channels
    # the moment never passes the yield, the soft recliner reaches it, yields and keeps its set
    assert soft["recliner_moment"].max() == pytest.approx(700.0)
    assert stiff["recliner_moment"].max() <= 1700.0 + 1e-9
    assert soft["recliner_plastic"].iloc[-1] > 1.0
    assert stiff["recliner_plastic"].iloc[-1] < soft["recliner_plastic"].iloc[-1]
    assert soft["recliner_plastic"].is_monotonic_increasing


def test_recliner_elastic_part_at_yield_is_the_yield_moment_over_its_stiffness():
    r = sled("k_joint=soft")
    ind = r.indicators
    k = make_cfg().seatback.recliner_stiffness
    m0 = r.channels["recliner_moment"].iloc[0]  # the settled occupant already leans on the seatback
    assert 0 < m0 < 700.0
    # rotations are counted from the settled posture: the elastic part grows by (yield - preload) / k
    assert ind["recliner_elastic_max"] == pytest.approx(math.degrees((700.0 - m0) / k), rel=1e-3)
    assert ind["recliner_plastic_final"] > 0 and ind["recliner_elastic_max"] < ind["recliner_rotation_max"]


def test_far_headrest_gives_more_extension_than_near():
    near = sled("d_x=near").indicators
    far = sled("d_x=far").indicators
    assert far["head_angle"] > near["head_angle"]
    assert far["headrest_contact_time"] > near["headrest_contact_time"]


def test_headrest_is_placed_at_the_design_distance():
    r = sled("d_x=near", *SHORT)
    back, face = np.array(r.settled["head_back"]), np.array(r.settled["headrest_face"])
    assert back[0] - face[0] == pytest.approx(0.05, abs=1e-9)
    assert back[1] == pytest.approx(face[1])


def test_cli_changes_exactly_what_it_says(tmp_path):
    run_dir = tmp_path / "run"
    over = ["neck=rid3", "seatback=global", "k_joint=stiff", "d_x=far", "k_lower=soft", "k_upper=stiff",
            "pulse.scale=0.8", "solver.dt=5e-5", "solver.duration=0.03", f"hydra.run.dir={run_dir}"]
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    p = subprocess.run([sys.executable, "-m", "pipeline.simulate", *over], cwd=ROOT, env=env,
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    for f in ("indicators.json", "channels.csv", "channels.json", "config.yaml", "summary.png", "kinematics.png"):
        assert (run_dir / f).is_file(), f
    from models.isomme import read_isomme

    iso = read_isomme(run_dir / "isomme")
    assert len(iso) == len(pd.read_csv(run_dir / "channels.csv"))
    c = yaml.safe_load((run_dir / "config.yaml").read_text())
    assert c["design"]["k_joint"] == {"level": "stiff", "yield_moment": 1700.0}
    assert c["design"]["d_x"]["distance"] == 0.10
    assert c["design"]["k_lower"]["level"] == "soft" and c["design"]["k_upper"]["stiffness"] == 35000.0
    assert c["pulse"]["scale"] == 0.8 and c["solver"]["dt"] == 5e-5
    ind = json.loads((run_dir / "indicators.json").read_text())
    for k in ("head_angle", "my_sup", "my_inf", "fx_sup", "fx_inf"):
        assert isinstance(ind[k], float) and isinstance(ind[f"{k}_time"], float)
    units = json.loads((run_dir / "channels.json").read_text())
    assert "J211" in units["oc_my"]["convention"]
    df = pd.read_csv(run_dir / "channels.csv")
    assert df["t"].iloc[-1] == pytest.approx(0.03)
    assert df["sled_ax"].iloc[-1] == pytest.approx(0.8 * DV * np.pi / 0.2 * np.sin(np.pi * 0.3), rel=1e-3)


def test_energy_account_closes():
    """Kinetic + gravity - pulse work - controller work stays constant (the integration), and the
    controllers only dissipate (damping, friction, recliner plasticity)."""
    df = sled().channels
    w = df["work_pulse"].iloc[-1]
    assert w > 300  # the 15 km/h pulse does work on the occupant in the sled frame
    assert np.abs(df["energy_balance"]).max() < 0.01 * w
    assert df["energy_dissipated"].min() > -0.01 * w
    assert df["energy_dissipated"].is_monotonic_increasing or np.diff(df["energy_dissipated"]).min() > -0.5


def test_indicators_carry_todays_whiplash_criteria():
    ind = sled().indicators
    for k in ("nic", "nkm", "nkm_mode", "rebound_velocity", "t1_ax_max", "headrest_contact_start",
              "headrest_contact_end", "oc_fz_max", "c7t1_my_min"):
        assert k in ind, k
    assert ind["nic"] > 0 and ind["nic_time"] <= ind["headrest_contact_end"]  # NIC until the contact ends
    assert ind["headrest_contact_start"] == pytest.approx(ind["headrest_contact_time"], abs=1e-3)
    assert ind["oc_fx_max"] == pytest.approx(ind["fx_sup"])  # the same peak, two names
