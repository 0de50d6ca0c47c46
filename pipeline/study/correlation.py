"""The model against a physical sled test: an ISO-MME test set read, mapped onto the model's channels, its pulse and
seat run through the model, every mapped channel rated by ISO/TS 18571 (pipeline/study/iso18571.py).

A test set is an ISO-MME data set (ISO/TS 13499; a folder holding its .mme, or a .zip archive of one), read by
models/isomme.py. Its seat is not in it (ISO-MME holds no seat stiffness or yield): the Hydra overrides of the
seat's configuration are in `seat.yaml` (a list under `overrides`) in the folder that holds the test set, or in
the file the command line names.

The mapping (`channels` of conf/correlate.yaml: model channel -> the test's ISO-MME code, or null for the
catalogue's own, models/channels.py) is checked against the catalogue and the test: a channel the catalogue does
not know or gives no ISO-MME code, a code the test does not hold, or a unit that does not convert to the
catalogue's is refused with one line naming the channel. Codes are matched on their first 15 characters (the
16th is the filter class the lab applied); a direction letter 1, 2 or 3 (ISO/TS 13499: x, y or z divergent from
SAE J211) where the catalogue has X, Y or Z, or the other way round, flips the sign. Units are converted to the
catalogue's SI unit.

Time zero is the test's (T0: Time of first sample counts from it), shifted by `time_zero` where the model's pulse
start is elsewhere in the test. The pulse is the test's sled acceleration from that time on, filtered at the sled
class's CFC and checked as every pulse file is (velocity change, duration, sign: models.pulse.sled_pulse_check);
it is written as a pulse CSV named by its content, so that the result cache keys the run by it. Both signals of a
channel are filtered with the same CFC (the catalogue's filter class at the run's `filters`, or `unclassed_cfc`
for a channel without one), each at its own rate, then rated on the metric's 10 kHz grid over the test's
interval of evaluation.
"""
from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from models.channels import BY_NAME, FILTER_CLASSES
from pipeline.frame.messages import Refusal
from pipeline.study import iso18571

_DIVERGENT = {"X": "1", "Y": "2", "Z": "3", "1": "X", "2": "Y", "3": "Z"}  # ISO/TS 13499 direction pairs


@dataclass
class Mapped:
    """One model channel and the test channel that holds it."""
    channel: str          # model channel (models/channels.py)
    code: str             # the test's ISO-MME code
    unit: str             # the catalogue's SI unit
    sign: float           # +1, or -1 where the test's direction is the divergent one
    cfc: int              # the filter class both are filtered with
    t: np.ndarray         # the test's times from the model's pulse start (s)
    y: np.ndarray         # the test's values in the catalogue's unit and sign, filtered at cfc
    window: tuple = ()    # (t_start, t_end) of the interval of evaluation


@dataclass
class TestSet:
    """A test set read and mapped: its name, header, pulse, seat overrides and mapped channels."""
    path: Path
    name: str
    header: dict
    pulse: object         # models.pulse.Pulse
    pulse_warnings: list
    seat: list            # Hydra overrides of the seat
    seat_file: str
    channels: dict = field(default_factory=dict)  # model channel -> Mapped

    @property
    def duration(self) -> float:
        """The run's length: to the end of the latest interval of evaluation."""
        return max(m.window[1] for m in self.channels.values())


def fail(key: str, message: str):
    raise Refusal(f"{key}: {message}", "input")


def read(path, key: str = "test"):
    """The header and channels of a test set (models.isomme.read_test), refused with one line if it cannot be
    read."""
    from models.isomme import read_test

    p = Path(str(path))
    if not p.exists():
        fail(f"{key} = {path}", "no such folder or archive; give an ISO-MME test set (a folder with its .mme file, "
             "or a .zip archive of one)")
    try:
        return read_test(p)
    except (OSError, ValueError, KeyError) as e:
        import zipfile

        if isinstance(e, zipfile.BadZipFile):
            fail(f"{key} = {path}", "not a readable .zip archive")
        fail(f"{key} = {path}", f"{e}")


def find(channels, code: str):
    """(the test channel holding `code`, its sign): the first 15 characters equal, or the direction letter the
    divergent one (sign -1); of several filter classes the least filtered (0, then A, B, ...)."""
    def candidates(c):
        return [ch for ch in channels if ch.code[:15].upper() == c[:15].upper()]

    hits = candidates(code)
    sign = 1.0
    if not hits and code[14] in _DIVERGENT:
        hits = candidates(code[:14] + _DIVERGENT[code[14]])
        sign = -1.0
    if not hits:
        return None, 0.0
    return sorted(hits, key=lambda ch: ch.code[15:].replace("0", " "))[0], sign


def cfc_of(channel: str, filters: dict, unclassed: int) -> int:
    c = BY_NAME[channel].cfc
    return int(filters[c]) if c is not None else int(unclassed)


def map_channel(channels, name: str, code, filters: dict, unclassed: int, time_zero: float) -> Mapped:
    """The test channel of model channel `name` (at `code`, or the catalogue's), in the catalogue's unit and sign,
    filtered at the channel's CFC; refused with one line naming the channel."""
    from models.filters import cfc
    from models.isomme import ISO_UNIT, convert

    key = f"channels.{name}"
    if name not in BY_NAME:
        fail(key, "not a channel of the catalogue (models/channels.py); accepted: "
             + ", ".join(c.name for c in BY_NAME.values() if c.iso))
    entry = BY_NAME[name]
    if code is None:
        if entry.iso is None:
            fail(key, "the catalogue gives it no ISO-MME code; give the test's code here")
        code = entry.iso[0]
    code = str(code).strip()
    if len(code) != 16:
        fail(key, f"code {code!r} has {len(code)} characters; an ISO-MME channel code has 16")
    ch, sign = find(channels, code)
    if ch is None:
        fail(key, f"the test has no channel {code[:15]}? ({len(channels)} channels: "
             + ", ".join(c.code for c in channels[:12]) + (" ..." if len(channels) > 12 else "") + ")")
    try:
        y = convert(ch.y, ch.unit, entry.unit)
    except ValueError:
        fail(key, f"unit {ch.unit!r} of {ch.code} ({ch.file}) cannot convert to {entry.unit} (accepted: a unit of "
             f"the same quantity, e.g. {ISO_UNIT.get(entry.unit, entry.unit)})")
    if not np.isfinite(y).all():
        fail(key, f"{ch.code} ({ch.file}) holds values that are not numbers (NOVALUE)")
    n = cfc_of(name, filters, unclassed)
    rate = 1.0 / float(ch.info["Sampling interval"])
    return Mapped(channel=name, code=ch.code, unit=entry.unit, sign=sign, cfc=n, t=ch.t - time_zero,
                  y=cfc(sign * y, rate, n))


def seat_file(test, seat: str = "") -> Path:
    """The seat's overrides: `seat` if given, else seat.yaml in the folder that holds the test set."""
    return Path(seat) if seat else Path(str(test)).resolve().parent / "seat.yaml"


def read_seat(path: Path, key: str = "seat") -> list:
    """The Hydra overrides of a seat file: a YAML mapping with a list of strings under `overrides`."""
    import yaml

    if not path.is_file():
        fail(f"{key} = {path}", "no such file; the seat's configuration (ISO-MME holds none) is a YAML with a list "
             "`overrides` of the model's Hydra overrides, seat.yaml beside the test set or named by seat=FILE")
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as e:
        fail(f"{key} = {path}", f"not readable YAML ({str(e).splitlines()[0]})")
    ov = data.get("overrides") if isinstance(data, dict) else None
    if not isinstance(ov, list) or not all(isinstance(o, str) and "=" in o for o in ov):
        fail(f"{key} = {path}", "needs a list `overrides` of key=value strings (the model's Hydra overrides)")
    return list(ov)


def load(test, cfg, filters: dict) -> TestSet:
    """A test set read, its pulse taken and checked, its channels mapped and their intervals of evaluation set
    (`cfg`: conf/correlate.yaml's keys channels, sled, unclassed_cfc, time_zero, seat, end_fraction)."""
    from models.errors import ConfigError
    from models.pulse import Pulse, sled_pulse_check

    header, channels = read(test)
    name = Path(str(test)).name
    if name.lower().endswith(".zip"):
        name = name[:-4]
    t0 = float(cfg.time_zero)
    unclassed = int(cfg.unclassed_cfc)
    sled = map_channel(channels, str(cfg.sled), None, filters, unclassed, t0) if cfg.sled else None
    if sled is None:
        fail("sled", "empty; name the channel whose test signal is the sled's acceleration (sled_ax)")
    keep = sled.t >= -1e-12
    if keep.sum() < 2:
        fail(f"test = {test}", f"the sled channel {sled.code} holds no samples from the pulse start on")
    pulse = Pulse(sled.t[keep] - sled.t[keep][0] + max(sled.t[keep][0], 0.0), sled.y[keep])
    where = f"test = {test}: sled channel {sled.code}"
    try:
        warnings = sled_pulse_check(pulse, where)
    except ConfigError as e:
        raise Refusal(str(e), "input") from None
    mapped = {}
    for ch, code in (cfg.channels or {}).items():
        if str(ch) == str(cfg.sled):
            fail(f"channels.{ch}", "is the sled channel: it drives the model, it is not rated")
        m = map_channel(channels, str(ch), code, filters, unclassed, t0)
        try:
            m.window = iso18571.window(m.t, m.y, 0.0, None, float(cfg.end_fraction))
        except iso18571.RatingError as e:
            fail(f"channels.{ch}", f"{m.code}: {e}")
        if m.window[1] - m.window[0] < iso18571.MIN_SAMPLES / iso18571.SAMPLE_RATE:
            fail(f"channels.{ch}", f"{m.code}: its event lasts {1e3 * (m.window[1] - m.window[0]):.1f} ms after "
                 "time zero; too short to rate")
        mapped[str(ch)] = m
    if not mapped:
        fail("channels", "empty; map at least one model channel to the test's")
    sf = seat_file(test, cfg.seat)
    return TestSet(path=Path(str(test)), name=name, header=header, pulse=pulse, pulse_warnings=warnings,
                   seat=read_seat(sf), seat_file=str(sf), channels=mapped)


def pulse_csv(pulse, folder) -> Path:
    """The pulse as a pulse CSV (time, acceleration) in `folder`, named by its content: the same test gives the
    same file, so that the result cache finds its runs again."""
    text = "time,acceleration\n" + "".join(f"{t:.7g},{a:.9g}\n" for t, a in zip(pulse.t, pulse.a))
    digest = hashlib.sha256(text.encode()).hexdigest()[:16]
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"pulse-{digest}.csv"
    if not path.is_file():
        tmp = path.with_suffix(f".tmp{np.random.randint(1 << 30)}")
        tmp.write_text(text)
        tmp.replace(path)
    return path


def run_overrides(test: TestSet, pulse_path: Path, extra=()) -> list:
    """The overrides of the model run of a test: its seat, its pulse, its duration, then `extra`."""
    return [*test.seat, "pulse=csv", f"pulse.path={pulse_path}", "pulse.scale=1.0",
            f"solver.duration={test.duration:.6g}", *extra]


def rate_run(test: TestSet, channels: pd.DataFrame, names=None) -> pd.DataFrame:
    """Every mapped channel of a test (or those in `names`) rated against the model's run (its channels table):
    the model's raw channel filtered at the same CFC (model_signal), both rated over the test's interval of
    evaluation."""
    rows = []
    for name, m in test.channels.items():
        if names is not None and name not in names:
            continue
        r = iso18571.rate(m.t, m.y, *model_signal(channels, m), *m.window)
        rows.append({"test": test.name, "channel": name, "code": m.code, "unit": m.unit, "cfc": m.cfc,
                     "sign": int(m.sign), **r})
    return pd.DataFrame(rows)


def model_signal(channels: pd.DataFrame, m: Mapped) -> tuple[np.ndarray, np.ndarray]:
    from models.filters import cfc

    t = channels["t"].to_numpy(float)
    return t, cfc(channels[m.channel].to_numpy(float), 1.0 / float(np.mean(np.diff(t))), m.cfc)


def filters_of(cfg_run) -> dict:
    """filter class -> CFC of a composed run config (its `filters`), the catalogue's classes."""
    return {k: int(cfg_run.filters[k]) for k in FILTER_CLASSES}


def overlay(test, channels, ratings, path: Path, start=None) -> None:
    """Each rated channel: the test and the model over the interval of evaluation, with the standard's inner (5 %)
    and outer (50 %) corridors about the test; `start`: another run's channels drawn too (dashed)."""
    from pipeline.frame.app import pyplot

    plt = pyplot()
    rated = [c for c in test.channels if c in set(ratings["channel"])]
    n = len(rated)
    cols = min(n, 2)
    rows = -(-n // cols)
    # (a fixed salt and no date: the SVG's bytes depend on its content only, as a tracked output's must, dvc.yaml)
    with plt.rc_context({"font.size": 7.5, "svg.fonttype": "none", "svg.hashsalt": "correlate"}):  # drawn at its printed size: text >= 7 pt
        fig, axes = plt.subplots(rows, cols, figsize=(6.7, 1.9 * rows + 0.5), squeeze=False)
        by = ratings.set_index("channel")
        for ax, name in zip(axes.flat, rated):
            _panel(ax, test.channels[name], channels, by.loc[name], start)
        for ax in list(axes.flat)[n:]:
            ax.axis("off")
        axes.flat[0].legend(fontsize=7, loc="best")
        fig.suptitle(f"{test.name}: test and model, ISO/TS 18571 corridors about the test", fontsize=8.5)
        fig.tight_layout()
        fig.savefig(path, dpi=150)
        fig.savefig(Path(path).with_suffix(".svg"), metadata={"Date": None})
    plt.close(fig)


def _panel(ax, m, channels, r, start) -> None:
    """One channel: the test with its corridors, the model, the start run dashed (if given), in the report's
    units (g, N, N m, deg, ms)."""
    from models.units import G

    unit = BY_NAME[m.channel].unit
    scale, unit = (1 / G, "g") if unit == "m/s^2" else (1.0, unit)
    inside = (m.t >= m.window[0]) & (m.t <= m.window[1])
    t, y = m.t[inside], m.y[inside] * scale
    peak = float(np.abs(y).max())
    for w, alpha in ((0.5, 0.12), (0.05, 0.3)):
        ax.fill_between(t * 1e3, y - w * peak, y + w * peak, color="tab:blue", alpha=alpha, lw=0,
                        label=f"corridor ±{w:.0%}")
    ax.plot(t * 1e3, y, color="tab:blue", lw=1.0, label="test")
    for chans, style, label in ((channels, "-", "model"), (start, "--", "model at the start")):
        if chans is None:
            continue
        tm, ym = model_signal(chans, m)
        keep = (tm >= m.window[0]) & (tm <= m.window[1])
        ax.plot(tm[keep] * 1e3, ym[keep] * scale, color="tab:red" if style == "-" else "tab:gray", lw=1.0, ls=style,
                label=label)
    entry = BY_NAME[m.channel]
    ax.set_title(f"{entry.iso[1] if entry.iso else m.channel}: {r['rating']:.3f} ({r['grade']})")
    ax.set_ylabel(unit)
    ax.set_xlabel("time from pulse start (ms)")
    ax.grid(alpha=0.3)
