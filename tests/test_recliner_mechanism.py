"""The recliner's mechanism the study reports, taken apart from the headrest.

The study: with a classical (stiff) upper seatback, a stiffer recliner raises the head-to-torso extension and the
neck moments, and the recliner's effect depends on the upper seatback (its Table 2: K-joint/K-upper significant
for the head angle and My-inf). Its mechanism is the torso's push: a recliner that holds passes the occupant's
load on to the thorax, a yielding one caps it. With the headrest moved out of the head's reach (30 cm, 120 ms) only
that push acts, and the model must show it with the study's sign and interaction. With the headrest in reach
the matrix shows the opposite sign today (issue 12): the yielding seatback carries the headrest away from the
head and the recliner's reserve caps the headrest force; this test keeps the first mechanism from being lost
while the second is worked on.
"""
import pytest

from conftest import sled

FREE = ("design.d_x.distance=0.30", "solver.duration=0.12", "seatback=advanced", "neck=biofidelic",
        "k_lower=soft")


def _run(k_joint, k_upper):
    return sled(*FREE, f"k_joint={k_joint}", f"k_upper={k_upper}").indicators


@pytest.mark.parametrize("k_upper", ["soft", "stiff"])
def test_without_the_headrest_a_stiffer_recliner_raises_extension_and_neck_moments(k_upper):
    soft, stiff = _run("soft", k_upper), _run("stiff", k_upper)
    assert stiff["head_angle"] > soft["head_angle"] + 3.0, (soft["head_angle"], stiff["head_angle"])
    assert stiff["my_inf"] > soft["my_inf"] + 3.0, (soft["my_inf"], stiff["my_inf"])
    assert stiff["my_sup"] > soft["my_sup"] + 3.0, (soft["my_sup"], stiff["my_sup"])
    assert stiff["recliner_rotation_max"] < soft["recliner_rotation_max"]  # the stiff one holds


def test_without_the_headrest_the_recliner_matters_more_behind_a_stiff_upper_seatback():
    """The K-joint/K-upper interaction: the stiff upper frame passes more of the thorax load to the recliner."""
    gain = {ku: _run("stiff", ku)["head_angle"] - _run("soft", ku)["head_angle"] for ku in ("soft", "stiff")}
    assert gain["stiff"] > gain["soft"] + 5.0, gain


# With the headrest in reach (far headrest, soft lower seatback: the study's tests 5/13 and 6/14), a recliner that
# yields early and far shows the study's mechanism and its K-joint/K-upper interaction: it eases the torso behind a
# stiff upper seatback (less extension than the holding recliner) and carries the headrest away from a torso sunk
# into a soft one (more). At the study's 700 N m the soft recliner of this model yields late, through the head's
# contact, and gives the opposite sign behind the stiff upper seatback (README, "The recliner's sign"); these
# tests keep the early-yield mechanism from being lost while that is worked on.
IN_REACH = ("seatback=advanced", "neck=biofidelic", "k_lower=soft", "d_x=far")


def _in_reach(k_upper, yield_moment):
    return sled(*IN_REACH, f"k_upper={k_upper}", f"design.k_joint.yield_moment={yield_moment}").indicators


def test_a_recliner_yielding_early_eases_the_torso_behind_a_stiff_upper_seatback():
    early, holding = _in_reach("stiff", 250.0), _in_reach("stiff", 1700.0)
    assert early["recliner_rotation_max"] > 15.0 > holding["recliner_rotation_max"], (early, holding)
    assert early["t1_ax_max"] < 0.75 * holding["t1_ax_max"], (early["t1_ax_max"], holding["t1_ax_max"])
    assert early["head_angle"] < holding["head_angle"] - 2.5, (early["head_angle"], holding["head_angle"])


def test_a_recliner_yielding_early_shows_the_k_joint_k_upper_interaction_with_the_headrest_in_reach():
    gain = {ku: _in_reach(ku, 1700.0)["head_angle"] - _in_reach(ku, 250.0)["head_angle"] for ku in ("soft", "stiff")}
    assert gain["soft"] < -5.0, gain  # behind a soft upper seatback the holding recliner keeps the headrest near
    assert gain["stiff"] - gain["soft"] > 10.0, gain


# At the study's 700 N m the soft recliner eases the neck when the torso is held to the seatback: behind an upper
# frame ten times the study's stiff one the thorax cannot sink away from the yielding seatback, the recliner caps
# its force from about 60 ms and T1 goes back with the seatback, so the head turns less before and after it meets
# the headrest. Behind the study's 350 N/cm the torso is not held so (README, "The recliner's sign"); this test keeps
# the mechanism from being lost while that is worked on.
def test_the_study_s_soft_recliner_eases_the_neck_when_the_torso_is_held_to_the_seatback():
    held = ("design.k_upper.stiffness=350000",)
    soft = sled(*IN_REACH, *held, "k_joint=soft").indicators
    stiff = sled(*IN_REACH, *held, "k_joint=stiff").indicators
    assert soft["recliner_plastic_final"] > 1.0 > abs(stiff["recliner_plastic_final"]), (soft, stiff)
    assert stiff["head_angle"] > soft["head_angle"] + 3.0, (soft["head_angle"], stiff["head_angle"])
    assert stiff["my_inf"] > soft["my_inf"] + 3.0, (soft["my_inf"], stiff["my_inf"])
    assert soft["headrest_contact_time"] > stiff["headrest_contact_time"]  # it eases the neck although later
