"""Typed stage configs: a dataclass per stage config, registered in Hydra's ConfigStore as the schema
`<stage>_schema` that the stage's YAML (conf/<stage>.yaml) names first in its defaults list. The values stay in
the YAML (DVC reads its params there, `dvc exp run -S conf/<stage>.yaml:key=value` sets them); the schema gives
every key its type (OmegaConf refuses a word where a number belongs, a key the schema does not know) and RULES
the range of each number (models/constraints.py, checked by the sled config's own loop, models.schema
`check_node`), so that a stage's `check` keeps only what a table cannot say (files, compositions, options of a
config group).

A list the stage checks with its own hint (a list of overrides, of options) is typed `Any`: its check says what a
list of that kind looks like, which a type error would not.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Dict, Optional

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING

from models.constraints import Interval, OneOf, WholeNumber, positive
from models.filters import CFC_CLASSES


# ----------------------------------------------------------------------------- anova
@dataclass
class AnovaCfg:
    matrix: str = MISSING  # the matrix stage's table1.csv
    output_dir: str = MISSING


# ----------------------------------------------------------------------------- validate_sled
@dataclass
class RigsCfg:  # the seatback part rigs (models/rigs.py)
    max_load: float = MISSING  # N the configured law carries at the rig's deepest push
    speed: float = MISSING  # m/s impactor
    dt: float = MISSING  # s


@dataclass
class ValidateSledCfg:
    models: Any = MISSING  # seatback options (a list)
    severities_kmh: Any = MISSING  # sled pulses' velocity changes (a list of km/h)
    fixed: Any = field(default_factory=list)  # overrides of every sled run and rig
    rigs: RigsCfg = field(default_factory=RigsCfg)
    n_jobs: int = -1
    output_dir: str = MISSING


# ----------------------------------------------------------------------------- correlate
@dataclass
class CorrelateCfg:
    test: str = ""  # the ISO-MME test set
    seat: str = ""  # the seat's overrides (YAML); empty: seat.yaml beside the test set
    extra: Any = field(default_factory=list)  # overrides of the model's run
    channels: Dict[str, Optional[str]] = field(default_factory=dict)  # model channel -> the test's ISO-MME code
    sled: str = "sled_ax"
    time_zero: float = 0.0  # s
    unclassed_cfc: int = 180
    end_fraction: float = 0.03
    output_dir: str = MISSING


# ----------------------------------------------------------------------------- report
@dataclass
class ReportInputs:  # the folders of the stages the report reads
    neck: str = MISSING
    sled: str = MISSING
    matrix: str = MISSING
    anova: str = MISSING
    sensitivity: str = MISSING
    identify: str = MISSING
    trends: str = MISSING
    correlate: str = MISSING


@dataclass
class ReportCfg:
    inputs: ReportInputs = field(default_factory=ReportInputs)
    reference: str = ""  # the study's tables; empty: reference/
    output_dir: str = MISSING
    rating_severity: str = "medium"  # a severity of conf/ratings/euroncap.yaml (checked by the stage)
    matrix_overrides: Any = None  # the matrix's overrides for the model section (a list), null: the matrix's own
    vector_stage_figures: bool = False


SCHEMAS = {"anova": AnovaCfg, "validate_sled": ValidateSledCfg, "correlate": CorrelateCfg, "report": ReportCfg}

# the range of every number of the stage configs (models.schema.check_node's loop reads it)
JOBS = WholeNumber(-1024, 1024, "joblib workers (-1: every core; 0 is refused by frame/checks.check_n_jobs)")
RULES: dict = {
    ValidateSledCfg: {"severities_kmh": positive(100.0, "km/h", "a sled pulse's velocity change"), "n_jobs": JOBS},
    RigsCfg: {"max_load": positive(1.0e5, "N", "the rigs push seat parts, some kN"),
              "speed": positive(10.0, "m/s", "a quasi-static rig moves at cm/s"),
              "dt": positive(0.01, "s")},
    CorrelateCfg: {"time_zero": Interval(-1.0, 1.0, unit="s", note="the test time of the model's pulse start"),
                   "unclassed_cfc": OneOf(CFC_CLASSES, "the SAE J211 classes"),
                   "end_fraction": Interval(0.0, 1.0, lo_open=True, hi_open=True, note="a share of the peak")},
}


def register() -> None:
    cs = ConfigStore.instance()
    for name, cls in SCHEMAS.items():
        cs.store(name=f"{name}_schema", node=cls)


register()


def check(name: str, cfg) -> None:
    """The rules of a stage config's numbers (RULES): the first one broken, as a Refusal of one line."""
    from models.schema import check_node
    from pipeline.frame.messages import Refusal

    msg = check_node(SCHEMAS[name], cfg, rules=RULES)
    if msg:
        raise Refusal(msg)
