"""The README's worked example of adding a criterion, run as written there: one decorated function makes a
criterion that `assess` computes, with its unit in UNITS, its row in the report's definitions table, and, with
its limits in a ratings YAML, its rating."""
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from conftest import ROOT
from models import criteria as cr
from models.channels import CHANNELS

FS = 10_000.0


def readme_blocks(heading: str) -> list[str]:
    """The indented code blocks of one README section, in order (their indentation removed)."""
    text = (ROOT / "README.md").read_text()
    start = text.index(f"\n{heading}\n")
    end = text.find("\n#", start + 1)  # the next heading, of any level
    blocks, current = [], []
    for line in text[start:end if end > 0 else None].splitlines():
        if line.startswith("    ") or (current and not line.strip()):
            current.append(line[4:])
        elif current:
            blocks.append("\n".join(current).strip("\n") + "\n")
            current = []
    if current:
        blocks.append("\n".join(current).strip("\n") + "\n")
    return blocks


@pytest.fixture
def example():
    code, limit = readme_blocks("### A criterion")
    before = (list(cr.REGISTRY), dict(cr.UNITS), list(cr.DEFINITIONS.items()), dict(cr.NAMES))
    namespace = {}
    exec(compile(code, "README.md (Extending: a criterion)", "exec"), namespace)
    fn = next(v for v in namespace.values() if hasattr(v, "criterion") and v.criterion.key == "head_ax_max")
    try:
        yield fn, yaml.safe_load(limit)
    finally:
        cr.unregister(fn)
        assert (list(cr.REGISTRY), dict(cr.UNITS), list(cr.DEFINITIONS.items()), dict(cr.NAMES)) == before


def _table():
    t = np.arange(int(0.2 * FS) + 1) / FS
    df = pd.DataFrame({name: np.zeros_like(t) for name in CHANNELS})
    df["t"] = t
    df["head_ax"] = 150.0 * np.exp(-(((t - 0.1) / 0.03) ** 2))  # a smooth 150 m/s^2 bump at 100 ms
    return df


def test_the_readme_example_is_a_criterion_of_assess(example):
    fn, _ = example
    out = cr.assess(_table(), FS)
    assert list(out)[-2:] == ["head_ax_max", "head_ax_max_time"]  # after the criteria defined before it
    assert out["head_ax_max"] == pytest.approx(150.0, rel=1e-3) and out["head_ax_max_time"] == pytest.approx(0.1)
    assert cr.UNITS["head_ax_max"] == "m/s^2" and cr.UNITS["head_ax_max_time"] == "s"
    assert fn(_table(), FS) == (out["head_ax_max"], out["head_ax_max_time"])  # the function itself is unchanged


def test_the_readme_example_is_in_the_reports_definitions_table(example):
    from pipeline.sections.criteria import criteria_definitions

    defs = criteria_definitions()
    row = defs[defs["criterion"] == "head x acceleration"]
    assert len(row) == 1 and row["formula"].iloc[0].startswith("largest head x acceleration")
    assert defs["criterion"].iloc[0] == "NIC"  # the registered criteria keep their order


def test_the_readme_example_is_rated_with_its_limits_in_yaml(example, tmp_path):
    from models.units import G
    from models.ratings import load_limits, rate

    _, limit = example
    name, spec = next(iter(limit.items()))
    path = tmp_path / "ratings.yaml"
    path.write_text(yaml.safe_dump({"severities": {"medium": {"criteria": {name: spec}}}}))
    limits = load_limits("medium", path)
    out = cr.assess(_table(), FS)
    r = rate(out, limits)["criteria"][name]
    assert r["value"] == pytest.approx(out["head_ax_max"] / G) and r["unit"] == "g"
    assert r["over_capping"] is False  # 15.3 g under its 20 g capping limit
    hard = cr.assess(_table().assign(head_ax=lambda d: d["head_ax"] * 2), FS)
    assert rate(hard, limits)["capped_by"] == [name]


def test_a_key_is_registered_once():
    with pytest.raises(ValueError, match="nic.*already registered"):
        cr.criterion("nic", "m^2/s^2", name="NIC again", formula="", source="")(lambda df: (0.0, 0.0))
    assert re.fullmatch(r"m\^2/s\^2", cr.UNITS["nic"])


# ----------------------------------------------------------------------------- a seat part
# Adding a seat part is its YAML, its dataclass field and one row of the part table (models/seat_parts.py): the
# three edits below, made on a copy of models/ and conf/, give a lumbar support (a foam plane on its own slide,
# no frame behind it) that the scene builds, the catalogue lists with its two channels, the indicators give a unit
# and the checks guard, with no other file touched.
PART_YAML = """
lumbar:                  # a lumbar support: foam on its own slide, meeting the lower thorax circle
  s0: 0.24
  s1: 0.36
  foam: {deflection_m: [0.0, 0.02, 0.05], load_N: [0.0, 100.0, 400.0]}
  frame_depth: 0.05      # no frame behind it (its row names none): unused
  foam_loss: 0.5
  frame_unloading: 0.0
  travel: 0.05
  contact:
    law: {deflection_m: [0.0, 0.01], load_N: [0.0, 1000.0]}
    damping: 500.0
    mu: 0.4
"""
PART_FIELD = ("    lower: PlaneCfg = MISSING\n", "    lumbar: PlaneCfg = MISSING\n")
PART_ROW = ('    Part("cushion"', '''    Part("lumbar", "plane", "lumbar", ("thorax_low",), "thorax_lumbar",
         ("11SEBAMI0000FO00", "Thorax to lumbar support normal force"),
         deflection=("lumbar support deflection, positive rearward", "11SEBAMI0000DS00",
                     "Lumbar support deflection", "rearward positive")),
''')
PART_CHECK = r"""
import sys
from hydra import compose, initialize_config_dir
sys.path.insert(0, sys.argv[1])
import models.schema as schema
from models.channels import BY_NAME
from models.errors import ConfigError
from models.indicators import UNITS
from models.isomme import channel_codes
from models.scene import Scene

def cfg(*o):
    with initialize_config_dir(config_dir=sys.argv[1] + "/conf", version_base="1.3"):
        return compose("config", overrides=list(o))

for model in ("global", "advanced"):
    c = cfg(f"seatback={model}")
    schema.validate(c)
    s = Scene(c)
    assert s.slide_names[:1] + s.slide_names[-2:-1] == ["upper_plane", "lumbar"], s.slide_names
    assert "thorax_lumbar" in s.interfaces and "lumbar" in s.seat.laws, s.interfaces
    assert {f"f_{i}" for i in s.interfaces} | {f"{n}_defl" for n in s.slide_names} <= set(BY_NAME)
    s.close()
assert BY_NAME["f_thorax_lumbar"].unit == "N" and BY_NAME["lumbar_defl"].iso[0] == "11SEBAMI0000DS00"
assert "11SEBAMI0000FO00" in str(channel_codes()) and UNITS["lumbar_defl_max"] == "m"
for o, line in (("seatback.lumbar.s1=0.2", "seatback.lumbar.s1 = 0.2: must be > seatback.lumbar.s0 = 0.24"),
                ("seatback.lumbar.foam_loss=2", "seatback.lumbar.foam_loss = 2: accepted range"),
                ("seatback.mass=4.2", "seatback.mass = 4.2: must exceed the 4.2 kg of the parts it carries")):
    try:
        schema.validate(cfg(o))
        raise SystemExit(f"{o} accepted")
    except ConfigError as e:
        assert str(e).startswith(line), str(e)
print("ok")
"""


def test_a_seat_part_is_its_yaml_its_field_and_one_row(tmp_path):
    import filecmp
    import shutil
    import subprocess
    import sys

    tree = tmp_path / "tree"
    for d in ("models", "conf"):
        shutil.copytree(ROOT / d, tree / d, ignore=shutil.ignore_patterns("__pycache__"))
    edits = {"conf/seatback/global.yaml": lambda s: s + PART_YAML,
             "models/schema.py": lambda s: s.replace(PART_FIELD[0], PART_FIELD[0] + PART_FIELD[1], 1),
             "models/seat_parts.py": lambda s: s.replace(PART_ROW[0], PART_ROW[1] + PART_ROW[0], 1)}
    for path, edit in edits.items():
        text = (tree / path).read_text()
        assert edit(text) != text, path  # the anchor of the edit is still there
        (tree / path).write_text(edit(text))
    changed = []
    for d in ("models", "conf"):
        cmp = [filecmp.dircmp(ROOT / d, tree / d, ignore=["__pycache__"])]
        while cmp:
            c = cmp.pop()
            changed += [str((Path(c.right) / f).relative_to(tree)) for f in c.diff_files + c.right_only]
            cmp += list(c.subdirs.values())
    assert sorted(changed) == sorted(edits)
    out = subprocess.run([sys.executable, "-c", PART_CHECK, str(tree)], cwd=tree, capture_output=True, text=True,
                         timeout=600)
    assert out.returncode == 0 and out.stdout.strip().endswith("ok"), out.stderr[-3000:]
