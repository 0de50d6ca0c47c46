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
from models.schema import RULES as SLED_RULES
from models.schema import Dx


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


# ----------------------------------------------------------------------------- matrix
@dataclass
class MatrixCfg:
    design: Any = MISSING  # factor -> its levels (the stage checks what a design looks like)
    fixed: Any = field(default_factory=list)  # overrides of every cell
    out_of_reach: Optional[float] = None  # m behind the head, null: not run
    extra: Any = field(default_factory=list)
    launcher: str = "joblib"  # an option of hydra/launcher (checked by the stage)
    n_jobs: int = -1
    chunk_size: Optional[int] = None  # null: from the number of cells and the workers
    output_dir: str = MISSING
    reference: str = ""
    figures: bool = False


# ----------------------------------------------------------------------------- trends
@dataclass
class TrendsCfg:
    parameters_from: str = "identify"  # identify or "" (checked by the stage)
    more: Any = field(default_factory=dict)  # name -> keys, bounds, log, unit, reason (the stage checks them)
    points: int = MISSING
    seed: int = MISSING
    robust: float = MISSING
    matrix: str = "matrix"
    extra: Any = field(default_factory=list)
    model_table: str = MISSING
    output_dir: str = MISSING
    reference: str = ""


# ----------------------------------------------------------------------------- identify
@dataclass
class IdentifyObjective:
    cells: float = MISSING
    effects: float = MISSING


@dataclass
class Search:  # a search's budget: Sobol points, then Nelder-Mead evaluations
    initial: int = MISSING
    local: int = MISSING
    seed: int = MISSING


@dataclass
class IdentifyRigs:  # validate_sled's rigs (RigsCfg) where a value is given
    max_load: Optional[float] = None  # N
    speed: Optional[float] = None  # m/s
    dt: Optional[float] = None  # s


@dataclass
class IdentifySensitivity:
    step: float = MISSING  # share of the box
    min_effect: float = MISSING


@dataclass
class IdentifyCfg:
    target: str = "study"  # study or test (checked by the stage)
    fit: str = "even"  # even or odd
    parameters: Any = MISSING  # name -> keys, bounds, log, unit, reason (the stage checks them)
    objective: IdentifyObjective = field(default_factory=IdentifyObjective)
    search: Search = field(default_factory=Search)
    write: bool = False
    rig_tolerance: float = MISSING
    rigs: IdentifyRigs = field(default_factory=IdentifyRigs)
    write_to: str = MISSING
    matrix: str = "matrix"
    extra: Any = field(default_factory=list)
    output_dir: str = MISSING
    reference: str = ""
    test: Any = field(default_factory=list)  # one path or a list
    held_out_test: Any = field(default_factory=list)
    correlate: str = "correlate"
    fit_channels: Any = field(default_factory=list)
    held_out_channels: Any = field(default_factory=list)
    channel_weights: Any = field(default_factory=dict)  # channel -> weight (the test fit checks them)
    test_parameters: Any = field(default_factory=list)
    sensitivity: IdentifySensitivity = field(default_factory=IdentifySensitivity)
    test_search: Search = field(default_factory=Search)
    n_jobs: int = -1


# ----------------------------------------------------------------------------- sensitivity
@dataclass
class SensitivityMethod:
    name: str = MISSING  # morris or sobol (checked by the stage, with the closest name)
    n: int = MISSING
    levels: int = MISSING
    second_order: bool = True
    seed: int = MISSING
    bootstrap: int = MISSING
    confidence: float = MISSING


@dataclass
class SensitivityRatings:
    file: str = ""
    severity: str = "medium"  # a severity of the ratings file (checked by the stage)
    limit: str = "capping"  # capping, lpl or hpl (checked by the stage)
    criteria: Any = "all"  # all or a list of the rating's criteria


@dataclass
class SensitivitySurface:
    kind: str = "gp"  # gp or poly (checked by the stage)
    degree: int = MISSING
    folds: int = MISSING
    max_samples: int = MISSING
    seed: int = MISSING


@dataclass
class SensitivityMaps:
    pairs: Any = field(default_factory=list)  # [[a, b], ...] parameter names
    grid: int = MISSING
    at: Any = field(default_factory=dict)  # name -> a value within its bounds (checked by the stage)


@dataclass
class SensitivityAcross:
    parameter: Optional[str] = None
    values: Any = field(default_factory=list)  # within the parameter's bounds (checked by the stage)


@dataclass
class SensitivityCompare:
    objectives: Any = field(default_factory=list)
    swap: Any = field(default_factory=list)
    across: Optional[SensitivityAcross] = field(default_factory=SensitivityAcross)


@dataclass
class SensitivityCfg:
    parameters: Any = None  # from the config group space (conf/space/): name -> keys or blend, bounds, unit, label
    evaluator: str = "sled"  # sled or function (checked by the stage)
    function: str = ""
    hold: Any = field(default_factory=dict)  # name -> a value within its bounds (checked by the stage)
    method: SensitivityMethod = field(default_factory=SensitivityMethod)
    base: Any = field(default_factory=list)
    matrix: str = "matrix"
    extra: Any = field(default_factory=list)
    launcher: str = ""
    n_jobs: Optional[int] = None  # null: the matrix's
    outputs: Any = MISSING
    ratings: SensitivityRatings = field(default_factory=SensitivityRatings)
    surface: SensitivitySurface = field(default_factory=SensitivitySurface)
    maps: SensitivityMaps = field(default_factory=SensitivityMaps)
    optimise: bool = False
    objective: str = "rating"
    indicators: Any = MISSING
    compare: SensitivityCompare = field(default_factory=SensitivityCompare)
    output_dir: str = MISSING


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


SCHEMAS = {"validate_neck": ValidateNeckCfg, "anova": AnovaCfg, "validate_sled": ValidateSledCfg,
           "correlate": CorrelateCfg, "report": ReportCfg, "matrix": MatrixCfg, "trends": TrendsCfg,
           "identify": IdentifyCfg, "sensitivity": SensitivityCfg}
# the keys of a stage config that a config group of its defaults list fills (conf/space/ the sensitivity's
# parameters), not its YAML
FROM_GROUPS = {"sensitivity": ("parameters",)}

# the range of every number of the stage configs (models.schema.check_node's loop reads it)
JOBS = WholeNumber(-1024, 1024, "joblib workers (-1: every core; 0 is refused by frame/checks.check_n_jobs)")
S = positive(2.0, "s", "a pendulum or sled test lasts a fraction of a second")
T = non_negative(2.0, "s", "a time in such a test")
DEG = Interval(-180.0, 180.0, unit="deg")
NM = Interval(-1.0e3, 1.0e3, unit="N m", note="a neck's moment, ten times a dummy's peak")
SEED = WholeNumber(0, 2**32 - 1)  # numpy's seeds
RIGS = {"max_load": positive(1.0e5, "N", "the rigs push seat parts, some kN"),
        "speed": positive(10.0, "m/s", "a quasi-static rig moves at cm/s"),
        "dt": positive(0.01, "s")}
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
    RigsCfg: RIGS,
    CorrelateCfg: {"time_zero": Interval(-1.0, 1.0, unit="s", note="the test time of the model's pulse start"),
                   "unclassed_cfc": OneOf(CFC_CLASSES, "the SAE J211 classes"),
                   "end_fraction": Interval(0.0, 1.0, lo_open=True, hi_open=True, note="a share of the peak")},
    MatrixCfg: {"n_jobs": JOBS, "chunk_size": WholeNumber(1, 100_000),
                "out_of_reach": SLED_RULES[Dx]["distance"]},  # a headrest distance: the sled config's own rule
    TrendsCfg: {"points": WholeNumber(2, 4096), "seed": SEED,
                "robust": Interval(0.5, 1.0, lo_open=True, note="a share of the points")},
    IdentifyCfg: {"fit": OneOf(("even", "odd"), "the half fraction the fit sees"),
                  "rig_tolerance": positive(1.0, note="a component rig's relative error"), "n_jobs": JOBS},
    IdentifyObjective: {"cells": non_negative(1.0e3, note="a weight"), "effects": non_negative(1.0e3, note="a weight")},
    Search: {"initial": WholeNumber(0, 100_000), "local": WholeNumber(0, 100_000), "seed": SEED},
    IdentifyRigs: RIGS,
    IdentifySensitivity: {"step": positive(0.5, note="a share of the box"),
                          "min_effect": non_negative(1.0, note="a change of the mean rating")},
    SensitivityCfg: {"n_jobs": JOBS},
    SensitivityMethod: {"n": WholeNumber(2, 1_000_000),
                        "levels": WholeNumber(2, 1000), "seed": SEED,
                        "bootstrap": WholeNumber(10, 1_000_000),
                        "confidence": Interval(0.5, 1.0, hi_open=True, note="a confidence level, e.g. 0.95")},
    SensitivitySurface: {"degree": WholeNumber(1, 10),
                         "folds": WholeNumber(2, 1000),
                         "max_samples": WholeNumber(10, 1_000_000),
                         "seed": SEED},
    SensitivityMaps: {"grid": WholeNumber(5, 400)},
}


def register() -> None:
    cs = ConfigStore.instance()
    for name, cls in SCHEMAS.items():
        cs.store(name=f"{name}_schema", node=cls)


register()


def check(name: str, cfg) -> None:
    """The rules of a stage config's numbers (RULES): the first one broken, as a Refusal of one line. A config of
    the stage's own that does not name the schema (`--config-name`, or another matrix a stage runs on) is typed
    here first, its keys the schema knows merged onto it (a wrong type, a missing number: one line too)."""
    from omegaconf import OmegaConf
    from omegaconf.errors import MissingMandatoryValue, OmegaConfBaseException

    from models.schema import check_node
    from pipeline.frame.messages import Refusal

    cls = SCHEMAS[name]
    try:
        if OmegaConf.get_type(cfg) is not cls:
            known = {k: v for k, v in cfg.items() if k in cls.__dataclass_fields__}
            cfg = OmegaConf.merge(OmegaConf.structured(cls), known)
        msg = check_node(cls, cfg, rules=RULES)
    except MissingMandatoryValue as e:
        raise Refusal(f"{e.full_key}: missing; give its value (conf/{name}.yaml has one)") from None
    except OmegaConfBaseException as e:
        raise Refusal(f"{e.full_key} = {getattr(e, 'value', '?')}: {str(e).splitlines()[0]}") from None
    if msg:
        raise Refusal(msg)
