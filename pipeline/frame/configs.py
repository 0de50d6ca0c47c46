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
from typing import Any, Dict, List, Optional

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING

from models.constraints import Interval, OneOf, WholeNumber, non_negative, positive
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


# ----------------------------------------------------------------------------- validate_neck
@dataclass
class NeckStart:  # the calibration's start (models/neck_rigs.py)
    c_scale: float = MISSING
    h_scale: float = MISSING
    rom_ext_deg: float = MISSING


@dataclass
class NeckCalibration:
    start: NeckStart = field(default_factory=NeckStart)
    maxiter: int = MISSING
    tarriere_weight: float = MISSING
    rom_bounds_deg: List[float] = MISSING


@dataclass
class NeckRig:
    dt: float = MISSING  # s, the neck rigs' step
    settle_time: float = MISSING  # s


@dataclass
class MertzCorridor:  # the Mertz-Patrick extension corridor: moment against rotation
    angle_deg: List[float] = MISSING
    lower_Nm: List[float] = MISSING
    upper_Nm: List[float] = MISSING


@dataclass
class Mertz:
    severities_g: List[float] = MISSING
    pulse_duration: float = MISSING  # s
    duration: float = MISSING  # s
    corridor: MertzCorridor = field(default_factory=MertzCorridor)


@dataclass
class TarriereModel:  # the study's model's response in its Tarriere test
    peak_deg: float = MISSING
    time_s: float = MISSING


@dataclass
class Tarriere:
    mean_g: float = MISSING
    pulse_duration: float = MISSING  # s
    duration: float = MISSING  # s
    volunteers_deg: List[float] = MISSING
    time_range_s: List[float] = MISSING
    study_model: TarriereModel = field(default_factory=TarriereModel)


@dataclass
class CertificationTest:  # a Hybrid III neck pendulum test's corridors
    delta_v: float = MISSING  # m/s
    rotation_deg: List[float] = MISSING
    rotation_time_s: List[float] = MISSING
    moment_Nm: List[float] = MISSING
    moment_time_s: List[float] = MISSING
    zero_time_s: Optional[List[float]] = None


@dataclass
class Certification:
    extension: CertificationTest = field(default_factory=CertificationTest)
    flexion: CertificationTest = field(default_factory=CertificationTest)
    duration: float = MISSING  # s


@dataclass
class Minisled:
    necks: Any = MISSING  # neck options (a list)
    modes: Any = MISSING  # headrest options (a list)
    overrides: Any = MISSING  # the set-up's overrides (a list)
    alternatives: Any = None  # name -> overrides of another seat on the set-up
    duration: float = MISSING  # s


@dataclass
class ValidateNeckCfg:
    variants: Any = MISSING  # neck options (a list)
    calibrate: bool = False
    tune_hybrid3: bool = False
    hybrid3_start: Any = None  # six numbers (models/neck_rigs.py H3_PARAMS) or null
    calibration: NeckCalibration = field(default_factory=NeckCalibration)
    output_dir: str = MISSING
    n_jobs: int = -1
    rig: NeckRig = field(default_factory=NeckRig)
    mertz: Mertz = field(default_factory=Mertz)
    tarriere: Tarriere = field(default_factory=Tarriere)
    hybrid3_certification: Certification = field(default_factory=Certification)
    minisled: Minisled = field(default_factory=Minisled)


SCHEMAS = {"validate_neck": ValidateNeckCfg, "anova": AnovaCfg, "validate_sled": ValidateSledCfg, "correlate": CorrelateCfg, "report": ReportCfg}

# the range of every number of the stage configs (models.schema.check_node's loop reads it)
JOBS = WholeNumber(-1024, 1024, "joblib workers (-1: every core; 0 is refused by frame/checks.check_n_jobs)")
S = positive(2.0, "s", "a pendulum or sled test lasts a fraction of a second")
T = non_negative(2.0, "s", "a time in such a test")
DEG = Interval(-180.0, 180.0, unit="deg")
NM = Interval(-1.0e3, 1.0e3, unit="N m", note="a neck's moment, ten times a dummy's peak")
RULES: dict = {
    ValidateNeckCfg: {"n_jobs": JOBS},
    NeckStart: {"c_scale": positive(10.0), "h_scale": positive(10.0), "rom_ext_deg": positive(90.0, "deg")},
    NeckCalibration: {"maxiter": WholeNumber(1, 10_000), "tarriere_weight": non_negative(100.0),
                      "rom_bounds_deg": positive(90.0, "deg")},
    NeckRig: {"dt": positive(5.0e-4, "s", "the sled runs' own bound"), "settle_time": non_negative(5.0, "s")},
    MertzCorridor: {"angle_deg": DEG, "lower_Nm": NM, "upper_Nm": NM},
    Mertz: {"severities_g": positive(50.0, "g"), "pulse_duration": S, "duration": S},
    TarriereModel: {"peak_deg": DEG, "time_s": T},
    Tarriere: {"mean_g": positive(50.0, "g"), "pulse_duration": S, "duration": S, "volunteers_deg": DEG,
               "time_range_s": T},
    CertificationTest: {"delta_v": positive(50.0, "m/s"), "rotation_deg": DEG, "rotation_time_s": T,
                        "moment_Nm": NM, "moment_time_s": T, "zero_time_s": T},
    Certification: {"duration": S},
    Minisled: {"duration": S},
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
