"""The neck validation stage writes its figures, table and metrics, and reports every variant against every
corridor (a variant outside one is listed as failing it, not hidden)."""
import json
import os
import subprocess
import sys

import pandas as pd

from conftest import ROOT


def test_validate_neck_stage_writes_its_outputs(tmp_path):
    out = tmp_path / "validation" / "neck"
    # run from an empty folder: the mini-sled's runs go to the result cache under it (outputs/cache), not the tree's
    p = subprocess.run([sys.executable, "-m", "pipeline.validate_neck", f"output_dir={out}",
                        "variants=[rid3,hybrid3]", "rig.settle_time=0.1", "minisled.duration=0.12"],
                       cwd=tmp_path, env=dict(os.environ, PYTHONPATH=str(ROOT)), capture_output=True, text=True,
                       timeout=600)
    assert p.returncode == 0, p.stderr[-3000:]
    assert (tmp_path / "outputs" / "cache").is_dir()
    for f in ("mertz.png", "tarriere.png", "pendulum.png", "mertz.svg", "table.csv", "table.md", "metrics.json",
              "details.json", "minisled.png", "minisled_separation.png", "minisled.csv"):
        assert (out / f).is_file(), f
    assert not [q for q in out.parent.iterdir() if q.name.startswith(".")]  # the temp dir was moved in
    t = pd.read_csv(out / "table.csv")
    assert set(t["variant"]) == {"rid3", "hybrid3", "rid3 vs hybrid3"}
    assert {"mertz_3.2g", "mertz_5.0g", "tarriere", "pendulum_extension", "pendulum_flexion"} <= set(t["test"])
    assert (t["pass"] == (t["margin"] >= 0)).all()
    m = json.loads((out / "details.json").read_text())
    head = json.loads((out / "metrics.json").read_text())  # the headline numbers only (dvc metrics show)
    assert len((out / "metrics.json").read_text()) < 1000
    assert head["failed_checks"]["rid3"] == m["summary"]["rid3"]["checks"] - m["summary"]["rid3"]["passed"]
    assert head["minisled"]["separation"]["rid3"]["mean"] == m["minisled"]["separation"]["rid3"]["mean"]
    assert "APPROXIMATE reconstruction" in p.stdout  # said beside the PASS/FAIL rows, not only in the files
    for v in ("rid3", "hybrid3"):
        s = m["summary"][v]
        assert s["passed"] + len(t[(t.variant == v) & ~t["pass"]]) == s["checks"]
        assert len(s["failed"]) == len(set(t[(t.variant == v) & ~t["pass"]].apply(
            lambda r: f"{r.test}:{r.quantity}", axis=1)))
    assert "APPROXIMATE" in m["mertz_corridor"]["source"]
    # the RID3 replica is stiff against the Mertz corridor at 5 g (the study's Figure 7): reported as failing
    assert not t[(t.variant == "rid3") & (t.test == "mertz_5.0g")]["pass"].all()
    # the mini-sled: two necks against three headrests, and the study's finding judged from the separations
    mini = pd.read_csv(out / "minisled.csv")
    assert len(mini) == 6 and set(mini["headrest"]) == {"production", "locked", "rigid"}
    sep = m["minisled"]["separation"]
    row = t[(t.test == "minisled") & t.quantity.str.endswith("mean of the four measures")].iloc[0]
    assert row["value"] == __import__("pytest").approx(sep["rid3"]["mean"] - sep["hybrid3"]["mean"])
    assert m["minisled"]["finding_reproduced"] == bool(row["pass"])
    # the same tests on a rigid seat (minisled.alternatives), reported beside them: the seatback that turns no
    # more under the sled-fixed headrest changes what the rigid headrest does to the head, and the finding is
    # judged on its own separations
    alt = m["minisled"]["alternatives"]["rigid_seat"]
    assert alt["overrides"] == ["seatback.recliner_stiffness=1.0e6"]
    assert set(alt["separation"]) == {"rid3", "hybrid3"}
    assert alt["finding_reproduced"] == (alt["separation"]["rid3"]["mean"] > alt["separation"]["hybrid3"]["mean"])
    main_rigid = mini[(mini.neck == "hybrid3") & (mini.headrest == "rigid")].iloc[0]
    assert abs(alt["peaks"]["hybrid3"]["rigid"]["head_angle"] - main_rigid["head_angle"]) > 1.0
    assert head["minisled"]["rigid_seat"]["rid3"]["mean"] == alt["separation"]["rid3"]["mean"]


def test_hybrid3_yaml_writer_round_trips_the_recorded_tuning():
    """The Hybrid III tuning rewrites only the laws, the damping and its record: regenerated from the record,
    the file's laws are what they are, and every hand-written line stays."""
    import yaml

    from models import neck_rigs as nr
    from pipeline.validate_neck import HYBRID3_YAML, hybrid3_record, hybrid3_yaml

    text = HYBRID3_YAML.read_text()
    x = hybrid3_record(text)
    assert x is not None and len(x) == len(nr.H3_PARAMS)
    new = hybrid3_yaml(text, x, 1.0, 2.0)
    a, b = yaml.safe_load(text), yaml.safe_load(new)
    for law in ("column", "nodding"):
        for side in ("extension", "flexion"):
            assert b["laws"][law][side]["angle_deg"] == a["laws"][law][side]["angle_deg"]
            assert b["laws"][law][side]["moment_Nm"] == __import__("pytest").approx(
                a["laws"][law][side]["moment_Nm"], abs=2e-3)
    assert b["damping"] == a["damping"] and {k: v for k, v in a.items() if k != "laws"} == \
        {k: v for k, v in b.items() if k != "laws"}
    kept = [ln for ln in text.splitlines() if ln.startswith("#") and not ln.startswith("#   ")]
    assert all(ln in new.splitlines() for ln in kept)  # the reasoning is kept
    assert hybrid3_record(new) == __import__("pytest").approx(x) and "#   objective: 1" in new
    # other parameters change the laws and the record
    other = hybrid3_yaml(text, [2 * x[0], *x[1:]], 1.0, 2.0)
    assert yaml.safe_load(other)["laws"]["column"]["extension"]["moment_Nm"][1] > \
        1.9 * a["laws"]["column"]["extension"]["moment_Nm"][1]


def test_the_calibrated_neck_keeps_its_own_label():
    """The calibration writes conf/neck/biofidelic.yaml from the RID3 start: with the biofidelic neck's label,
    not RID3's (which the written file carried before)."""
    import yaml

    from conftest import make_cfg
    from pipeline.validate_neck import BIOFIDELIC_LABEL, BIOFIDELIC_YAML, biofidelic_yaml

    text = biofidelic_yaml(make_cfg("neck=rid3").neck, [1.0, 1.0, 10.0], 0.1, 0.2, {}, None)
    assert yaml.safe_load(text)["label"] == BIOFIDELIC_LABEL == yaml.safe_load(BIOFIDELIC_YAML.read_text())["label"]
