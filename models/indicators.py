"""The study's five neck indicators, as positive peak magnitudes (the way its Table 1 lists them).

- head_angle: peak head-to-torso extension (deg), 0 when the head never extends relative to the torso;
  split at the head's first contact with the headrest into `head_angle_at_contact` (the head-to-torso angle
  then, extension positive, negative when the head meets the headrest flexed) and `head_angle_after_contact`
  (the extension gained after it: the largest extension from the contact on, on the headrest or after leaving
  it, less the extension at contact, counted from 0 when the head arrives flexed; so head_angle = max(at
  contact, 0) + after contact when the peak comes after the contact); both None when the head never meets the
  headrest;
- my_sup / my_inf: peak extension moment at the occipital condyle / at C7-T1 (N m): the largest -My (SAE J211);
- fx_sup / fx_inf: peak rear-impact shear at the occipital condyle / at C7-T1 (N): the largest +Fx (SAE J211,
  the neck pushing the head forward as the torso is driven under it).
Neck loads are taken from their filtered channels (`<channel>_cfc<N>`, the CFC of their SAE J211 channel
class in the config's `filters`: by default forces CFC 1000, moments CFC 600). Each value comes with its time
from the pulse start under `<key>_time`. Today's whiplash criteria (NIC, Nkm and its modes, rebound velocity, T1
acceleration, head-restraint contact times, upper and lower neck peaks: models/criteria.py) follow them.
"""
from __future__ import annotations

import numpy as np

from . import seat_parts
from .filters import column


def _peak(t, x):
    i = int(np.argmax(x))
    return max(0.0, float(x[i])), float(t[i])


def contact_split(t, angle, first_contact) -> dict:
    """The head-to-torso extension at the head's first headrest contact (linear between samples) and the
    extension gained from then on (see the module's docstring); None for both without contact."""
    if first_contact is None:
        return {"head_angle_at_contact": None, "head_angle_after_contact": None}
    at = float(np.interp(first_contact, t, angle))
    later = angle[t >= first_contact]
    peak = float(later.max()) if later.size else at
    return {"head_angle_at_contact": at, "head_angle_after_contact": max(0.0, peak - max(at, 0.0))}


def compute(df, first_contact=None) -> dict:
    t = df["t"].to_numpy()
    out = {}
    for key, series in (
        ("head_angle", df["head_torso_angle"].to_numpy()),
        ("my_inf", -df[column(df, "c7t1_my")].to_numpy()),
        ("fx_inf", df[column(df, "c7t1_fx")].to_numpy()),
        ("my_sup", -df[column(df, "oc_my")].to_numpy()),
        ("fx_sup", df[column(df, "oc_fx")].to_numpy()),
    ):
        v, tv = _peak(t, series)
        out[key] = v
        out[f"{key}_time"] = tv
    out["headrest_contact_time"] = first_contact
    out.update(contact_split(t, df["head_torso_angle"].to_numpy(), first_contact))
    out["recliner_rotation_max"] = float(df["recliner_rot"].max())
    out["recliner_plastic_final"] = float(df["recliner_plastic"].iloc[-1])
    out["recliner_elastic_max"] = float(df["recliner_elastic"].max())  # the largest elastic (recoverable) part
    for c in [c for c in df.columns if c.endswith("_defl")]:  # every plane, beam and the headrest support
        out[f"{c}_max"] = float(df[c].max())
    out["head_headrest_force_max"] = float(df["f_head_headrest"].max())
    # today's consumer-test criteria beside the study's five (models/criteria.py: NIC, Nkm, rebound, T1 ...)
    from .criteria import assess

    rate = 1.0 / float(np.median(np.diff(t))) if len(t) > 1 else 1.0
    out.update({f"crit_{k}" if k in out else k: v for k, v in assess(df, rate).items()})
    return out


STUDY_KEYS = ("head_angle", "my_inf", "fx_inf", "my_sup", "fx_sup")  # the study's Table 1 order
# the reader's names of the study's five indicators: (in a table's header, in a sentence); the one home the
# report's glossary reads (pipeline/document/glossary.py)
LABELS = {"head_angle": ("Head angle", "head angle"), "my_inf": ("My-inf (C7/T1)", "My-inf"),
          "fx_inf": ("Fx-inf (C7/T1)", "Fx-inf"), "my_sup": ("My-sup (occipital condyle)", "My-sup"),
          "fx_sup": ("Fx-sup (occipital condyle)", "Fx-sup")}
UNITS = {"head_angle": "deg", "my_inf": "N m", "fx_inf": "N", "my_sup": "N m", "fx_sup": "N",
         "headrest_contact_time": "s", "head_angle_at_contact": "deg", "head_angle_after_contact": "deg",
         "recliner_rotation_max": "deg", "recliner_plastic_final": "deg",
         "recliner_elastic_max": "deg",
         "head_headrest_force_max": "N",
         **{f"{p}_defl_max": "m" for p in (*seat_parts.sprung(), "headrest")}}  # each slide's (models/seat_parts.py)
