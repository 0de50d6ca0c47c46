"""Mistakes a new user makes, through the real command lines of every app: each is refused with exit code 2 and
one line on stderr ("<kind> error: ..." naming the key or file and what is accepted), before anything is
written. Every case runs in its own empty working directory (the apps' outputs/, Hydra's run record and the
result cache are relative to it), which must still be empty afterwards.

The cases run two at a time in one fixture (each is a fresh process of about a second), the tests then check
their results one by one. What each key of the sled config accepts is not listed here: tests/test_schema_rules.py
generates those cases from the rules' table and runs them in-process."""
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import pytest

from conftest import ROOT

REF = ROOT / "reference" / "paper_table1.csv"


def _pulse(rows):
    return "time,acceleration\n" + "".join(f"{t:g},{a:g}\n" for t, a in rows)


def _half_sine(scale_t=1.0, scale_a=1.0, sign=1.0):
    import math

    peak = 15 / 3.6 * math.pi / 0.2
    return _pulse([(i * 0.005 * scale_t, sign * scale_a * peak * math.sin(math.pi * i / 20)) for i in range(21)])


FILES = {  # written into the shared input folder {f}
    "ms.csv": _half_sine(scale_t=1000.0),  # times in ms
    "mm.csv": _half_sine(scale_a=1000.0),  # acceleration in mm/s^2
    "g.csv": _half_sine(scale_a=1 / 9.81),  # acceleration in g
    "negative.csv": _half_sine(sign=-1.0),  # forward negative
    "velocity.csv": _pulse([(i * 0.01, 15.0 * min(1.0, i / 10)) for i in range(21)]),  # km/h in the column
    "a_file": "not a directory\n",
}

SIM = ["solver.duration=0.02"]  # never reached: every case is refused before it runs

CASES = [  # (id, app, arguments, what the one line must name)
    # --- simulate: run length, closed schema with +, pulse files, Hydra's command line
    # the rule of each key of the sled config (models.schema.RULES) is tested in-process for every key by
    # tests/test_schema_rules.py; these two show the command line's exit, line and empty directory for it
    ("NaN where a number belongs", "simulate", ["occupant.posture_deg.torso=nan"],
     "occupant.posture_deg.torso = nan: accepted range [-90, 90] deg"),
    ("an absurd magnitude", "simulate", ["neck.incline_deg=1e6"], "neck.incline_deg = 1e+06: accepted range"),
    ("run too short for the criteria", "simulate", ["solver.duration=0.001"], "solver.duration >= 0.0016"),
    ("misspelled key added with +", "simulate", ["+solver.dtt=1e-5", *SIM], "solver.dtt"),
    ("misspelled key added with ++", "simulate", ["++solver.dtt=1e-5", *SIM], "did you mean solver.dt"),
    ("misspelled group added with +", "simulate", ["+k_jiont=soft", *SIM], "k_jiont"),
    ("pulse times in ms", "simulate", ["pulse=csv", "pulse.path={f}/ms.csv"], "are the times in ms"),
    ("pulse in mm/s^2", "simulate", ["pulse=csv", "pulse.path={f}/mm.csv"], "mm/s^2"),
    ("pulse in g", "simulate", ["pulse=csv", "pulse.path={f}/g.csv"], "in g?"),
    ("pulse of the wrong sign", "simulate", ["pulse=csv", "pulse.path={f}/negative.csv"], "wrong sign"),
    ("a velocity in the acceleration column", "simulate", ["pulse=csv", "pulse.path={f}/velocity.csv"],
     "velocity.csv"),
    ("pulse file that does not exist", "simulate", ["pulse=csv", "pulse.path={f}/nope.csv"], "nope.csv"),
    ("pulse.path without pulse=csv", "simulate", ["pulse.path={f}/ms.csv"], "pulse=csv"),
    ("bad choice of a Hydra flag", "simulate", ["--cfg", "jbo"], "--cfg"),
    ("a config key written as a flag", "simulate", ["--dt=1e-5"], "solver.dt=1e-5"),
    ("unknown level in a multirun", "simulate", ["-m", "k_joint=soft,medium", *SIM], "k_joint/medium"),
    ("run directory is a file", "simulate", ["hydra.run.dir={f}/a_file", *SIM], "hydra.run.dir"),
    ("unwritable sweep directory", "simulate", ["-m", "d_x=near,far", "hydra.sweep.dir=/proc/sweep", *SIM],
     "hydra.sweep.dir"),
    # --- matrix
    ("unknown factor", "matrix", ["+design.k_jiont=[soft]"], "design.k_jiont"),
    ("unknown level", "matrix", ["design.k_joint=[soft,medium]"], "medium"),
    ("factor as a single value", "matrix", ["design.k_joint=soft"], "design.k_joint=[soft]"),
    ("empty design", "matrix", ["design={}"], "design"),
    ("duplicated level", "matrix", ["design.d_x=[near,near]"], "design.d_x"),
    ("bad fixed override", "matrix", ["fixed=['neck=foo']"], "neck/foo"),
    ("misspelled key in fixed", "matrix", ["fixed=['+solver.dtt=1e-5']"], "solver.dtt"),
    ("bad extra override", "matrix", ["extra=['solver.dt=fast']"], "solver.dt"),
    ("headrest out of reach beyond the distance range", "matrix", ["out_of_reach=0.5"],
     "out_of_reach = 0.5: accepted range (0, 0.3] m"),
    ("headrest out of reach not a distance", "matrix", ["out_of_reach=far"], "out_of_reach = far"),
    ("unquoted list override", "matrix", ["extra=[cache.dir=/x]"], "extra=\"['cache.dir=/x']\""),
    ("fixed override that fails every cell", "matrix", ["fixed=['design.d_x.distance=-0.01']"],
     "design.d_x.distance"),
    ("a seatback inertia its parts exceed (the scene's check)", "matrix", ["extra=['seatback.iyy=0.3']"],
     "seatback.iyy = 0.3"),
    ("a seatback lighter than its parts", "simulate", ["seatback.mass=3"], "seatback.mass = 3"),
    ("unknown launcher", "matrix", ["launcher=jobib"], "did you mean joblib"),
    ("non-integer n_jobs", "matrix", ["n_jobs=two"], "n_jobs"),
    ("fractional n_jobs", "matrix", ["n_jobs=1.5"], "n_jobs"),
    ("unwritable output_dir", "matrix", ["output_dir=/proc/matrix"], "output_dir"),
    ("output_dir is a file", "matrix", ["output_dir={f}/a_file"], "output_dir"),
    ("misspelled matrix key", "matrix", ["+n_job=2"], "n_job"),
    ("missing reference table", "matrix", ["reference={f}/nope.csv"], "reference"),
    # --- anova
    ("matrix file not found", "anova", ["matrix={f}/nope.csv"], "nope.csv"),
    ("matrix with a missing cell", "anova", ["matrix={f}/missing.csv"], "missing cell"),
    ("criteria that do not vary", "anova", ["matrix={f}/constant.csv"], "no criterion varies"),
    ("not a CSV", "anova", ["matrix={f}/garbage.csv"], "garbage.csv"),
    ("unknown key", "anova", ["+matrx={f}/table1.csv"], "matrx"),
    ("misspelled key without +", "anova", ["outpt_dir=x"], "outpt_dir"),
    ("unwritable output_dir", "anova", ["matrix={f}/table1.csv", "output_dir=/proc/anova"], "output_dir"),
    # --- validate_neck
    ("unknown variant", "validate_neck", ["variants=[rid4]"], "variants[0] = rid4"),
    ("variants as a single value", "validate_neck", ["variants=rid3"], "variants"),
    ("misspelled key", "validate_neck", ["+variant=[rid3]"], "variant"),
    ("workers not a number", "validate_neck", ["n_jobs=two"], "n_jobs = two"),
    ("unknown mini-sled headrest", "validate_neck", ["minisled.modes=[prod]"], "minisled.modes"),
    ("unknown mini-sled neck", "validate_neck", ["minisled.necks=[rid4]"], "minisled.necks"),
    ("mini-sled seat out of range", "validate_neck", ["minisled.alternatives.rigid_seat=['seatback.recliner_stiffness=-1']"],
     "minisled.alternatives.rigid_seat"),
    # a typed switch (pipeline/frame/configs.py) takes what OmegaConf reads as a boolean (true, yes, on, 1)
    ("switch that is not a boolean", "validate_neck", ["calibrate=maybe"], "calibrate = maybe: must be true or false"),
    ("rig step of zero", "validate_neck", ["rig.dt=0"], "rig.dt"),
    ("unwritable output_dir", "validate_neck", ["output_dir=/proc/neck"], "output_dir"),
    # --- validate_sled
    ("unknown seatback model", "validate_sled", ["models=[glob]"], "models[0] = glob"),
    ("zero severity", "validate_sled", ["severities_kmh=[0]"], "severities_kmh"),
    ("bad fixed override", "validate_sled", ["fixed=['neck=foo']"], "neck/foo"),
    ("unquoted fixed list", "validate_sled", ["fixed=[neck=rid3]"], "quoted"),
    ("fixed pulse.path without pulse=csv", "validate_sled", ["fixed=['pulse.path=/x.csv']"], "pulse=csv"),
    ("misspelled rig key", "validate_sled", ["+rigs.speeed=0.01"], "rigs.speeed"),
    ("no workers", "validate_sled", ["n_jobs=0"], "n_jobs = 0"),
    ("unwritable output_dir", "validate_sled", ["output_dir=/proc/sled"], "output_dir"),
    # --- report (inputs folders of the stages, output_dir)
    ("missing matrix folder", "report", ["inputs.matrix={f}/nope"], "inputs.matrix"),
    ("incomplete matrix", "report", ["inputs.matrix={f}/bad_matrix", "{inputs}"], "missing cell"),
    ("unknown rating severity", "report", ["rating_severity=med", "{inputs}"], "rating_severity"),
    ("reference folder without the tables", "report", ["reference={f}", "{inputs}"], "reference"),
    ("bad matrix_overrides", "report", ["matrix_overrides=['neck=foo']", "{inputs}"], "neck/foo"),
    ("unknown inputs key", "report", ["+inputs.nek={f}", "{inputs}"], "inputs.nek"),
    ("unwritable output_dir", "report", ["output_dir=/proc/report", "{inputs}"], "output_dir"),
]


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    files = tmp_path_factory.mktemp("inputs")
    for name, text in FILES.items():
        (files / name).write_text(text)
    ref = REF.read_text().splitlines()
    (files / "table1.csv").write_text("\n".join(ref) + "\n")
    (files / "missing.csv").write_text("\n".join(ref[:-1]) + "\n")
    (files / "garbage.csv").write_bytes(b"\x00\xff\x00binary\n\x01")
    import pandas as pd

    df = pd.read_csv(REF)
    for c in ("head_angle", "my_inf", "fx_inf", "my_sup", "fx_sup"):
        df[c] = 1.0
    df.to_csv(files / "constant.csv", index=False)
    for d, name, text in (("matrix", "table1.csv", "\n".join(ref) + "\n"),
                          ("bad_matrix", "table1.csv", "\n".join(ref[:-1]) + "\n"),
                          ("anova", "significance.csv", "criterion,term,p_value,level\n"),
                          ("sled", "components.csv", "rig\n")):
        (files / d).mkdir()
        (files / d / name).write_text(text)
    inputs = [f"inputs.matrix={files / 'matrix'}", f"inputs.anova={files / 'anova'}", f"inputs.sled={files / 'sled'}"]
    runs = tmp_path_factory.mktemp("runs")
    env = dict(os.environ, PYTHONPATH=str(ROOT))

    def run(i):
        case, app, args, _ = CASES[i]
        argv = []
        for a in args:
            if a == "{inputs}":
                argv += [x for x in inputs if x.split("=")[0] not in {y.split("=")[0] for y in args}]
            else:
                argv.append(a.replace("{f}", str(files)))
        cwd = runs / f"case{i}"
        cwd.mkdir()
        p = subprocess.run([sys.executable, "-m", f"pipeline.{app}", *argv], cwd=cwd, env=env,
                           capture_output=True, text=True, timeout=300)
        return p, sorted(q.name for q in cwd.iterdir())

    with ThreadPoolExecutor(2) as pool:
        return list(pool.map(run, range(len(CASES))))


def test_there_are_enough_cases_for_every_app():
    apps = [c[1] for c in CASES]
    assert len(CASES) >= 40
    for app in ("simulate", "matrix", "anova", "validate_neck", "validate_sled", "report"):  # the first apps
        assert apps.count(app) >= 5, app


@pytest.mark.parametrize("i", range(len(CASES)), ids=[f"{c[1]}: {c[0]}" for c in CASES])
def test_refused_with_one_line_and_nothing_written(results, i):
    case, app, args, names = CASES[i]
    p, left = results[i]
    lines = [ln for ln in p.stderr.splitlines() if ln.strip()]
    assert p.returncode == 2, (case, p.returncode, p.stderr[-2000:])
    assert len(lines) == 1, p.stderr[-2000:]
    assert " error: " in lines[0] and names in lines[0], lines[0]
    assert "Traceback" not in p.stderr
    assert left == [], f"left behind: {left}"  # no outputs/, no Hydra run directory, no cache entry
