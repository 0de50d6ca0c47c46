"""The head's extension split at its first contact with the headrest (models/indicators.py `contact_split`).

The split tells a seat engineer where the extension comes from: before contact it is the head-to-headrest
distance and the torso's push; after contact it is what the headrest and the seatback under it let the head do.
"""
import numpy as np
import pytest

from conftest import sled
from models.indicators import contact_split

T = np.linspace(0.0, 0.2, 201)


def test_the_split_interpolates_at_contact_and_counts_the_extension_gained_after_it():
    angle = 100.0 * T  # 1 deg per 10 ms until 150 ms, then back down
    angle[T > 0.15] = 15.0 - 100.0 * (T[T > 0.15] - 0.15)
    s = contact_split(T, angle, 0.0805)
    assert s["head_angle_at_contact"] == pytest.approx(8.05)
    assert s["head_angle_after_contact"] == pytest.approx(15.0 - 8.05)


def test_a_head_arriving_flexed_counts_its_extension_from_zero():
    angle = np.where(T < 0.07, -3.0, -3.0 + 200.0 * (T - 0.07))
    angle = np.minimum(angle, 9.0)
    s = contact_split(T, angle, 0.07)
    assert s["head_angle_at_contact"] == pytest.approx(-3.0)
    assert s["head_angle_after_contact"] == pytest.approx(9.0)  # the peak, all of it gained after the contact


def test_a_peak_before_the_contact_adds_nothing_after_it():
    angle = 20.0 * np.sin(np.pi * T / 0.2)  # peaks at 100 ms
    s = contact_split(T, angle, 0.15)
    assert s["head_angle_after_contact"] == 0.0
    assert s["head_angle_at_contact"] == pytest.approx(20.0 * np.sin(np.pi * 0.75), abs=0.05)


def test_without_contact_both_parts_are_none():
    assert contact_split(T, T, None) == {"head_angle_at_contact": None, "head_angle_after_contact": None}
    free = sled("design.d_x.distance=0.30", "solver.duration=0.12").indicators
    assert free["headrest_contact_time"] is None
    assert free["head_angle_at_contact"] is None and free["head_angle_after_contact"] is None


@pytest.mark.parametrize("k_upper", ["soft", "stiff"])
def test_a_far_headrest_lets_the_head_extend_further_before_it_meets_it(k_upper):
    """The study's D-x mechanism: with the headrest 10 cm away the head has extended well before it arrives; 5 cm
    away it arrives with almost none. The two parts add up to the peak."""
    near = sled("d_x=near", f"k_upper={k_upper}").indicators
    far = sled("d_x=far", f"k_upper={k_upper}").indicators
    assert far["head_angle_at_contact"] > near["head_angle_at_contact"] + 5.0, (near, far)
    assert near["head_angle_at_contact"] < 5.0
    for ind in (near, far):
        assert ind["head_angle"] == pytest.approx(max(ind["head_angle_at_contact"], 0.0)
                                                  + ind["head_angle_after_contact"], abs=1e-6)
